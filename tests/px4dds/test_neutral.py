"""px4dds is neutral ground: importing every px4dds module loads neither unicontrol_offboard
nor plant (checked in a fresh interpreter, and by a static scan of the import statements)."""
import ast
import json
import pkgutil
import subprocess
import sys
from pathlib import Path

import px4dds
import px4dds.types

ROOT = Path(__file__).resolve().parents[2]
SIDES = ("unicontrol_offboard", "plant")


def _modules() -> list[str]:
    names = [f"px4dds.{m.name}" for m in pkgutil.iter_modules(px4dds.__path__)]
    names += [f"px4dds.types.{m.name}" for m in pkgutil.iter_modules(px4dds.types.__path__)]
    return sorted(names)


def test_static_scan():
    bad = []
    for path in sorted((ROOT / "px4dds").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            mods = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                    [node.module] if isinstance(node, ast.ImportFrom) and node.module else [])
            bad += [f"{path.name}: {m}" for m in mods if m.split(".")[0] in SIDES]
    assert not bad, bad


def test_fresh_interpreter_loads_no_side():
    modules = _modules()
    assert {"px4dds.config", "px4dds.topics", "px4dds.qos", "px4dds.version",
            "px4dds.types.sets"} <= set(modules)
    code = ("import importlib, json, sys\n"
            f"for m in {modules!r}:\n    importlib.import_module(m)\n"
            f"print(json.dumps(sorted(k for k in sys.modules if k.split('.')[0] in {SIDES!r})))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
