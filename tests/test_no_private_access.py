"""No module reads or writes another object's ``_private`` names (.dev/HELPERS.md, issue 12 §4).

Scans every package of the repository with ``ast`` for ``X._name`` where ``X`` is not ``self``/``cls`` (nor
``super()``, which is ``self``) and ``_name`` is not a dunder, and for ``from M import _name``. Each hit fails
with its file:line, unless it is a genuine library API (:data:`LIBRARY_API`) or still on the
:data:`TEMPORARY_REACH_INS` list.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("unicontrol_offboard", "plant", "mavio", "px4dds", "simspec", "unicontrol_data")  # the missing ones are skipped

# Library APIs whose public names begin with an underscore. Keep this very short.
LIBRARY_API = {
    "_make",  # collections.namedtuple's documented constructor (underscored not to clash with field names)
    "_replace",  # collections.namedtuple
    "_asdict",  # collections.namedtuple
    "_fields",  # collections.namedtuple
}

# TEMPORARY — reach-ins outside this branch's part (the Session, unicontrol_offboard/link/): other engineers
# are removing them on their branches (issue 12). The lead empties this list when merging; a reach-in not
# listed here fails the test. Keyed by (file, expression), so moving lines does not matter.
TEMPORARY_REACH_INS = {
}


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _is_own(value: ast.expr) -> bool:
    """``self``, ``cls`` or ``super()``: the object's own attributes."""
    if isinstance(value, ast.Name):
        return value.id in ("self", "cls")
    return isinstance(value, ast.Call) and isinstance(value.func, ast.Name) and value.func.id == "super"


def reach_ins(source: str, filename: str = "<source>") -> list[tuple[int, str]]:
    """``(line, expression)`` of every access to another object's private name in ``source``."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Attribute) and _private(node.attr) and not _is_own(node.value):
            if node.attr not in LIBRARY_API:
                found.append((node.lineno, ast.unparse(node)))
        elif isinstance(node, ast.ImportFrom):
            for alias in node.names:
                if _private(alias.name):
                    found.append((node.lineno, f"from {'.' * node.level}{node.module or ''} import {alias.name}"))
    return sorted(found)


def _package_files():
    for pkg in PACKAGES:
        if (ROOT / pkg).is_dir():
            yield from sorted((ROOT / pkg).rglob("*.py"))


def test_the_scanner_sees_reach_ins_and_lets_own_names_be():
    src = ("class A:\n"
           "    def f(self, other):\n"
           "        self._mine = cls_ok = super()._base()\n"
           "        other._theirs = 1\n"
           "        return other.__class__, p._make([]), self.x._deep\n"
           "from .fly import _parse_sets\n")
    assert reach_ins(src) == [(4, "other._theirs"), (5, "self.x._deep"), (6, "from .fly import _parse_sets")]


def test_no_module_reaches_into_another_objects_private_names():
    files = list(_package_files())
    assert any(f.parts[-3:-1] == ("unicontrol_offboard", "link") for f in files)  # the scan covers link/
    new = []
    for path in files:
        rel = path.relative_to(ROOT).as_posix()
        for line, expr in reach_ins(path.read_text(encoding="utf-8"), rel):
            if (rel, expr) not in TEMPORARY_REACH_INS:
                new.append(f"{rel}:{line}: {expr}")
    assert not new, "reach-ins into another object's private names (use or add a public API):\n" + "\n".join(new)


def test_the_session_package_has_no_reach_ins_at_all():
    """unicontrol_offboard/link/ apart from the byte layer moving to mavio/ (transport, framing, url,
    serial_tty, tlog: not touched on this branch)."""
    byte_layer = {"transport.py", "framing.py", "url.py", "serial_tty.py", "tlog.py"}
    link = ROOT / "unicontrol_offboard" / "link"
    hits = [f"{p.name}:{line}: {expr}" for p in sorted(link.glob("*.py")) if p.name not in byte_layer
            for line, expr in reach_ins(p.read_text(encoding="utf-8"), p.name)]
    assert hits == []
