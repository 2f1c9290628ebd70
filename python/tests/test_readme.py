"""The README's Python example runs as written (from the source tree, as the README says)."""
import contextlib
import io
import os
import re

from conftest import ROOT


def test_readme_python_example_runs():
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- python-example -->\n```python\n(.*?)```\n<!-- /python-example -->", text, re.S)
    assert m, "README.md has no python-example block"
    code = m.group(1)
    assert len(code.strip().splitlines()) <= 10
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    lines = out.getvalue().splitlines()
    assert "csg-tl" in out.getvalue()          # the evaluation table
    assert lines[-2].startswith("csg-os SR ") and lines[-1].startswith("frontier SR ")
