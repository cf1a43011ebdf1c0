#!/usr/bin/env bash
# The mechanical part of issue 28's move of the shared utilities out of plant/ (and of the
# disturbance bounds out of studies/scaleout/): git mv of the files still in their old place,
# then every reference to the old paths in the tree rewritten to the new ones. Idempotent: run it
# again after merging a branch that still names an old path, and it rewrites only those.
#
#   plant/json_reader.{h,cc}            -> common/json_reader.{h,cc}
#   plant/input_error.{h,cc}            -> common/input_error.{h,cc}
#   studies/analysis/json_output.{h,cc} -> common/json_output.{h,cc}
#   studies/scaleout/bounds.{h,cc}      -> studies/simulation/bounds.{h,cc}
#
# The rewrite covers the tracked *.h, *.cc, CMakeLists.txt, *.cmake, *.py, *.md, *.sh and the
# fuzzers' *.dict files (their entries quote include lines); this script is left out, since it
# names the old paths. It touches paths only: the CMake targets are edited by hand.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
self=scripts/dev/move_to_common.sh

# old new: one path stem per line (.h and .cc follow it).
moves=(
  "plant/json_reader common/json_reader"
  "plant/input_error common/input_error"
  "studies/analysis/json_output common/json_output"
  "studies/scaleout/bounds studies/simulation/bounds"
)

for move in "${moves[@]}"; do
  read -r old new <<<"$move"
  for ext in h cc; do
    if [[ -e "$old.$ext" && ! -e "$new.$ext" ]]; then
      mkdir -p "$(dirname "$new.$ext")"
      git mv "$old.$ext" "$new.$ext"
      echo "moved $old.$ext -> $new.$ext"
    elif [[ -e "$old.$ext" ]]; then
      echo "both $old.$ext and $new.$ext exist: merge them by hand" >&2
      exit 1
    fi
  done
done

# One sed expression per move: the stem followed by anything but a word character, so that
# plant/json_reader.h, `plant/json_reader.{h,cc}` and "plant/json_reader." match, and a longer
# name (studies/scaleout/bounds_x.h) does not.
expressions=()
for move in "${moves[@]}"; do
  read -r old new <<<"$move"
  expressions+=(-e "s#\\b${old}\\b#${new}#g")
done

mapfile -t files < <(git ls-files -- '*.h' '*.cc' '*CMakeLists.txt' '*.cmake' '*.cmake.in' \
  '*.py' '*.md' '*.sh' '*.dict' | grep -vxF "$self")
pattern=$(printf '%s\n' "${moves[@]}" | awk '{print $1}' | paste -sd'|')
changed=0
sorted=()
for file in "${files[@]}"; do
  [[ -f "$file" ]] || continue
  if grep -qE "\\b(${pattern})\\b" "$file"; then
    sed -i "${expressions[@]}" "$file"
    case "$file" in *.h | *.cc) sorted+=("$file") ;; esac
    echo "rewrote $file"
    changed=$((changed + 1))
  fi
done
# A renamed include may now be out of order in its block: each run of consecutive
# `#include "..."` lines of a rewritten C++ file is sorted again (clang-format's order, by bytes);
# no other line moves.
if ((${#sorted[@]})); then
  python3 - "${sorted[@]}" <<'PY'
import sys

for path in sys.argv[1:]:
    with open(path) as f:
        lines = f.read().split("\n")
    out, block = [], []
    for line in lines + [None]:
        if line is not None and line.startswith('#include "'):
            block.append(line)
            continue
        out.extend(sorted(block))
        block = []
        if line is not None:
            out.append(line)
    with open(path, "w") as f:
        f.write("\n".join(out))
PY
fi
echo "$changed files rewritten"
