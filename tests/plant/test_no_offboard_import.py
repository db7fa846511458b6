"""The plant is the real world: it never imports ``unicontrol_offboard`` (the controller's model
of the world). Checked twice: a static scan of every import statement in plant/, and importing
every plant module in a fresh interpreter and looking at sys.modules."""

from __future__ import annotations

import plant

from ..import_scan import ROOT, imports, imports_of_package, loaded_after_importing, package_modules

FORBIDDEN = "unicontrol_offboard"


def test_static_scan_finds_no_offboard_import():
    assert len(list((ROOT / "plant").rglob("*.py"))) >= 8
    bad = imports_of_package("plant", FORBIDDEN)
    assert not bad, bad


def test_the_scanner_sees_all_import_forms(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import os\nimport unicontrol_offboard.frames as f\nfrom unicontrol_offboard import airframe\n"
                     "def g():\n    import importlib\n    return importlib.import_module('unicontrol_offboard')\n")
    mods = [m for _, m in imports(probe)]
    assert mods.count("unicontrol_offboard") == 2 and "unicontrol_offboard.frames" in mods


def test_importing_every_plant_module_loads_no_offboard_module():
    modules = package_modules(plant)
    assert {"plant.physics.model", "plant.sensors.models", "plant.physics.wind", "plant.pixhawk.vehicle",
            "plant.hil.bridge"} <= set(modules)
    assert loaded_after_importing(modules, FORBIDDEN) == []
