"""The data both processes read — airframe files, the plant's JSBSim models, missions — wherever unicontrol is
installed.

In a wheel they are package data: ``unicontrol_data/airframes`` (``*.toml`` and ``jsbsim/``) and
``unicontrol_data/missions``. In a source checkout (and an editable install of one) they are the repository's own
``airframes/`` and ``missions/``: pyproject.toml maps those folders to these two sub-packages, and this package
finds them beside itself, so a checkout (or a git worktree) always reads its own files. Read them with
:func:`airframes_dir`, :func:`missions_dir` and :func:`jsbsim_dir`, never by a path relative to a module.

This package imports neither ``unicontrol_offboard`` nor ``plant``: both read it.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent
if (_CHECKOUT / "airframes" / "__init__.py").is_file() and (_CHECKOUT / "pyproject.toml").is_file():
    # a source checkout: the data folders are the repository's, beside this package (see the docstring)
    __path__.append(str(_CHECKOUT))  # noqa: F821 - a package's own __path__


def _folder(package: str) -> Path:
    root = resources.files(package)
    path = Path(str(root))
    if not path.is_dir():  # pragma: no cover - a zipped install; unicontrol is never installed zipped
        raise RuntimeError(f"{package}: the data must be on the file system, not in {root}")
    return path


def airframes_dir() -> Path:
    """The bundled airframe files (``NAME.toml``: Tables 1-3 with units and sources)."""
    return _folder("unicontrol_data.airframes")


def jsbsim_dir() -> Path:
    """The plant's JSBSim models: ``aircraft/NAME/NAME.xml``, ``systems/``, ``engine/``."""
    return airframes_dir() / "jsbsim"


def missions_dir() -> Path:
    """The bundled mission files (``NAME.toml``)."""
    return _folder("unicontrol_data.missions")
