"""Shared helpers of the Python tests: where the source tree, the tools and the public data are."""
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("CSG_SOURCE_DIR", Path(__file__).resolve().parents[2]))
TOOLS = Path(os.environ.get("CSG_TOOLS_DIR", ROOT / "build" / "tools"))
DATA = Path(os.environ.get("CSG_DATA_DIR", ROOT.parent / "shared" / "data"))
APARTMENT = ROOT / "data" / "scenes" / "apartment.json"


def tool(name, *args, check=True):
    """Runs build/tools/<name> and returns the completed process (stdout, stderr as text)."""
    exe = TOOLS / name
    if not exe.is_file():
        pytest.skip(f"{exe} is not built")
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{name} exited {p.returncode}: {p.stderr}")
    return p


def need_data(*parts):
    p = DATA.joinpath(*parts)
    if not p.exists():
        pytest.skip(f"public data not found: {p} (set CSG_DATA_DIR)")
    return p


@pytest.fixture(scope="session")
def localizer():
    import csg
    return csg.Localizer()


def jsonl(text):
    return [json.loads(line) for line in text.splitlines() if line.strip()]
