"""README's Python example runs as written, from the source tree, and its Python law tracks."""

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def test_readme_python_example_runs():
    readme = (SOURCE_DIR / "README.md").read_text()
    section = readme.split("## From Python", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    result = subprocess.run([sys.executable, "-c", code], cwd=SOURCE_DIR, env=dict(os.environ),
                            capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stderr
    printed = eval(result.stdout.strip())  # [(label, mean RMS position error [m]), ...]
    assert [label for label, _ in printed] == ["my_pd", "pid"]
    assert all(0.0 < rms < 0.1 for _, rms in printed), printed
