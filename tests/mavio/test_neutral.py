"""mavio belongs to neither side: it imports neither ``plant`` nor ``unicontrol_offboard`` (both import it)."""

from __future__ import annotations

import json
import pkgutil
import subprocess
import sys
from pathlib import Path

import mavio
from tests.plant.test_no_offboard_import import _imports

ROOT = Path(__file__).resolve().parents[2]
SIDES = ("plant", "unicontrol_offboard")


def test_static_scan_finds_no_import_of_either_side():
    files = sorted((ROOT / "mavio").rglob("*.py"))
    assert len(files) >= 10
    bad = [f"{f.relative_to(ROOT)}:{line} imports {mod}" for f in files for line, mod in _imports(f)
           if mod.split(".")[0] in SIDES]
    assert not bad, bad


def test_importing_every_mavio_module_loads_neither_side():
    modules = sorted(m.name for m in pkgutil.walk_packages(mavio.__path__, "mavio."))
    code = ("import importlib, json, sys\n"
            f"for m in {modules!r}:\n"
            "    importlib.import_module(m)\n"
            f"print(json.dumps(sorted(k for k in sys.modules if k.split('.')[0] in {SIDES!r})))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
