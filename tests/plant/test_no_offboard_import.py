"""The plant is the real world: it never imports ``unicontrol_offboard`` (the controller's model
of the world). Checked twice: a static scan of every import statement in plant/, and importing
every plant module in a fresh interpreter and looking at sys.modules."""

from __future__ import annotations

import ast
import json
import pkgutil
import subprocess
import sys
from pathlib import Path

import plant

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN = "unicontrol_offboard"


def imports_in(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text(), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
        elif isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", "")) in (
                "import_module", "__import__") and node.args and isinstance(node.args[0], ast.Constant):
            found.append((node.lineno, str(node.args[0].value)))
    return found


def test_static_scan_finds_no_offboard_import():
    files = sorted((ROOT / "plant").rglob("*.py"))
    assert len(files) >= 8
    bad = [f"{f.relative_to(ROOT)}:{line} imports {mod}" for f in files for line, mod in imports_in(f)
           if mod == FORBIDDEN or mod.startswith(FORBIDDEN + ".")]
    assert not bad, bad


def test_the_scanner_sees_all_import_forms(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import os\nimport unicontrol_offboard.frames as f\nfrom unicontrol_offboard import airframe\n"
                     "def g():\n    import importlib\n    return importlib.import_module('unicontrol_offboard')\n")
    mods = [m for _, m in imports_in(probe)]
    assert mods.count("unicontrol_offboard") == 2 and "unicontrol_offboard.frames" in mods


def test_importing_every_plant_module_loads_no_offboard_module():
    modules = sorted(m.name for m in pkgutil.walk_packages(plant.__path__, "plant.")
                     if not m.name.endswith("__main__"))  # __main__ would run the command line
    assert {"plant.physics.model", "plant.sensors.models", "plant.physics.wind", "plant.pixhawk.vehicle",
            "plant.hil.bridge"} <= set(modules)
    code = ("import importlib, json, sys\n"
            f"mods = {modules!r}\n"
            "for m in mods:\n"
            "    importlib.import_module(m)\n"
            "print(json.dumps(sorted(k for k in sys.modules if k.split('.')[0] == 'unicontrol_offboard')))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
