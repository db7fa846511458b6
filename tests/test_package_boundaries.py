"""Who may import whom. The plant is the real world: it never imports ``unicontrol_offboard`` (the controller's
model of the world); the offboard process starts the plant (``python -m plant``) but never imports it. What both
agree on lives in neutral packages that import neither: ``mavio`` (MAVLink I/O), ``px4dds`` (PX4's uXRCE-DDS
wire), ``simspec`` (the plant's option grammar, e.g. the wind spec a mission names) and ``unicontrol_data`` (the
bundled airframes, models and missions). Each rule is checked twice: a static scan of every import statement,
and importing every module of the package in a fresh interpreter and looking at sys.modules."""

from __future__ import annotations

import importlib

import pytest

from .import_scan import ROOT, imports, imports_of_package, loaded_after_importing, package_modules

SIDES = ("plant", "unicontrol_offboard")
NEUTRAL = ("mavio", "px4dds", "simspec", "unicontrol_data")
RULES = [("plant", "unicontrol_offboard"), ("unicontrol_offboard", "plant")] + \
        [(n, side) for n in NEUTRAL for side in SIDES]


@pytest.mark.parametrize("package, forbidden", RULES, ids=[f"{p}-not-{f}" for p, f in RULES])
def test_static_scan(package, forbidden):
    assert len(list((ROOT / package).rglob("*.py"))) >= 1
    assert imports_of_package(package, forbidden) == []


@pytest.mark.parametrize("package", ("plant", "unicontrol_offboard") + NEUTRAL)
def test_importing_every_module_loads_no_forbidden_package(package):
    modules = package_modules(importlib.import_module(package))
    assert modules or package in ("simspec", "unicontrol_data")
    for forbidden in {f for p, f in RULES if p == package}:
        assert loaded_after_importing(modules + [package], forbidden) == [], (package, forbidden)


def test_the_walk_sees_the_sub_packages():
    import plant
    import unicontrol_offboard

    assert {"plant.physics.model", "plant.sensors.models", "plant.physics.wind", "plant.pixhawk.vehicle",
            "plant.hil.bridge"} <= set(package_modules(plant))
    assert {"unicontrol_offboard.missions.wind_spec", "unicontrol_offboard.runner.session_flow",
            "unicontrol_offboard.link.dds.link", "unicontrol_offboard.cli.fly"} <= set(package_modules(unicontrol_offboard))


def test_the_scanner_sees_all_import_forms(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import os\nimport unicontrol_offboard.frames as f\nfrom unicontrol_offboard import airframe\n"
                     "from plant.physics.wind import parse_wind\n"
                     "def g():\n    import importlib\n    return importlib.import_module('unicontrol_offboard')\n")
    mods = [m for _, m in imports(probe)]
    assert mods.count("unicontrol_offboard") == 2 and "unicontrol_offboard.frames" in mods
    assert "plant.physics.wind" in mods


def test_the_offboard_wind_check_is_the_plants_grammar():
    import simspec
    from plant.physics import wind as plant_wind  # a test may import both; the processes may not
    from unicontrol_offboard.missions import wind_spec

    assert wind_spec.parse_wind is plant_wind.parse_wind is simspec.parse_wind
    assert wind_spec.WindSpecError is plant_wind.WindSpecError
