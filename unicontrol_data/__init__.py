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

import importlib.util
import sys
from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent
_FOLDERS = ("airframes", "missions")


def _bind_checkout_folders() -> None:
    """In a source checkout, make ``unicontrol_data.airframes`` / ``.missions`` the repository's own folders
    (in a wheel they are real sub-packages here, and this does nothing)."""
    here = Path(__file__).resolve().parent
    for name in _FOLDERS:
        folder = _CHECKOUT / name
        if (here / name).is_dir() or not (folder / "__init__.py").is_file():
            continue
        full = f"{__name__}.{name}"
        if full in sys.modules:
            continue
        spec = importlib.util.spec_from_file_location(full, folder / "__init__.py",
                                                      submodule_search_locations=[str(folder)])
        module = importlib.util.module_from_spec(spec)
        sys.modules[full] = module
        spec.loader.exec_module(module)


if (_CHECKOUT / "pyproject.toml").is_file():
    _bind_checkout_folders()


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
