"""Who imports whom, for the tests that keep the packages apart (plant ↛ unicontrol_offboard,
unicontrol_offboard ↛ plant, the neutral packages ↛ either): every import statement of a file, and the
modules a fresh interpreter has loaded after importing a list of modules."""

from __future__ import annotations

import ast
import json
import pkgutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def imports(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every ``import M``, absolute ``from M import …`` and ``import_module("M")`` /
    ``__import__("M")`` with a constant name in ``path``, at any depth (inside functions too)."""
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


def imports_of_package(package: str, forbidden: str) -> list[str]:
    """``file:line imports M`` for every import of ``forbidden`` (or a sub-module) in the package's folder."""
    files = sorted((ROOT / package).rglob("*.py"))
    return [f"{f.relative_to(ROOT)}:{line} imports {mod}" for f in files for line, mod in imports(f)
            if mod == forbidden or mod.startswith(forbidden + ".")]


def package_modules(package) -> list[str]:
    """Every module of an imported package, sub-packages included, but no ``__main__`` (it would run)."""
    return sorted(m.name for m in pkgutil.walk_packages(package.__path__, package.__name__ + ".")
                  if not m.name.endswith("__main__"))


def loaded_after_importing(modules: list[str], top_level: str) -> list[str]:
    """The modules of the top-level package ``top_level`` in ``sys.modules`` of a fresh interpreter (run from the
    repository root) after importing ``modules``."""
    code = ("import importlib, json, sys\n"
            f"for m in {modules!r}:\n"
            "    importlib.import_module(m)\n"
            f"print(json.dumps(sorted(k for k in sys.modules if k.split('.')[0] == {top_level!r})))\n")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout.strip().splitlines()[-1])
