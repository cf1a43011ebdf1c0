#!/usr/bin/python3
"""README.md's and docs/results.md's generated sections are what scripts/update_readme.py writes
from the published tables: `update_readme.py --check` on both, on the built tree.

    generated_test.py --source DIR --build DIR

The chattering table needs the trace of smc_eal on paper_helix, which is not committed; the
test writes it with the built program (`uvmsbench simulate`, as scripts/run_studies.sh does)
into a scratch folder laid out as the repository's root (README.md, docs/results.md and
results/ as links and copies), so that nothing is written into the source tree and every
relative path the sections print is the one they print in the tree.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", required=True)
    parser.add_argument("--build", required=True)
    args = parser.parse_args()
    source, build = os.path.abspath(args.source), os.path.abspath(args.build)
    root = tempfile.mkdtemp(prefix="uvms_generated_")
    try:
        for name in ("scripts", "studies", "plant", "schemas"):
            os.symlink(os.path.join(source, name), os.path.join(root, name))
        os.makedirs(os.path.join(root, "docs"))
        shutil.copy(os.path.join(source, "README.md"), root)
        shutil.copy(os.path.join(source, "docs", "results.md"), os.path.join(root, "docs"))
        os.makedirs(os.path.join(root, "results", "traces"))
        for name in os.listdir(os.path.join(source, "results")):
            if name != "traces":
                os.symlink(os.path.join(source, "results", name), os.path.join(root, "results", name))
        trace = subprocess.run(
            [os.path.join(build, "studies", "uvmsbench"), "simulate", "studies/paper_helix.json",
             "--controller", "smc_eal", "--trace", "results/traces/paper_helix_smc_eal.csv"],
            cwd=root, capture_output=True, text=True, timeout=120)
        if trace.returncode != 0:
            print(f"FAIL uvmsbench simulate exited {trace.returncode}: {trace.stderr}")
            return 1
        check = subprocess.run([sys.executable, "scripts/update_readme.py", "--check"], cwd=root,
                               capture_output=True, text=True, timeout=120)
        print(check.stderr, end="")
        if check.returncode != 0:
            print("FAIL the generated sections are stale: run scripts/run_studies.sh, or "
                  "/usr/bin/python3 scripts/update_readme.py after writing the paper_helix traces")
            return 1
        print("ok   README.md and docs/results.md are what update_readme.py writes")
        return 0
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
