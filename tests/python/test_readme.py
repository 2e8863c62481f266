"""The README's Python example works as written (from the repository root)."""
import os
import re
import subprocess

from conftest import SOURCE_DIR


def test_readme_python_example(tmp_path):
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        readme = f.read()
    section = readme.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 10
    # A scratch "repository root": the scenarios, and out/ in the temporary folder.
    os.symlink(os.path.join(SOURCE_DIR, "scenarios"), tmp_path / "scenarios")
    p = subprocess.run(["/usr/bin/python3", "-c", code], cwd=tmp_path, capture_output=True,
                       text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    # The comments' numbers are what the code prints.
    assert lines[0] == "0.97 (2001, 6, 2)"
    assert re.fullmatch(r"\d+ of 100 seeds reach rendezvous", lines[1]), lines[1]
    assert (tmp_path / "out" / "experiment1_py" / "report.html").is_file()
    assert (tmp_path / "out" / "experiment1_py" / "figures" / "total_distance.png").is_file()
