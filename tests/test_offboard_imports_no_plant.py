"""The offboard process starts the plant (runner/sil.py runs ``python -m plant``) but never imports it, as the
plant never imports the offboard process (tests/plant/test_no_offboard_import.py): what both need to agree on —
the plant's option grammar, e.g. the wind spec a mission names — lives in the neutral ``simspec`` package, which
imports neither. Checked as the plant's rule is: a static scan of every import statement, and importing every
module in a fresh interpreter and looking at sys.modules."""

from __future__ import annotations

import simspec
import unicontrol_offboard

from .import_scan import imports, imports_of_package, loaded_after_importing, package_modules


def test_static_scan_finds_no_plant_import_in_the_offboard_process():
    assert imports_of_package("unicontrol_offboard", "plant") == []


def test_simspec_imports_neither_side():
    assert imports_of_package("simspec", "plant") == [] and imports_of_package("simspec", "unicontrol_offboard") == []


def test_the_scan_would_see_one(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import planter\nfrom plant.physics.wind import parse_wind\n"
                     "def f():\n    import importlib\n    return importlib.import_module('plant')\n")
    found = [m for _, m in imports(probe)]
    assert "plant.physics.wind" in found and "plant" in found and "planter" in found


def test_importing_every_offboard_module_loads_no_plant_module():
    modules = package_modules(unicontrol_offboard)
    assert {"unicontrol_offboard.missions.wind_spec", "unicontrol_offboard.missions.loader",
            "unicontrol_offboard.runner.session_flow", "unicontrol_offboard.cli.fly"} <= set(modules)
    assert loaded_after_importing(modules + package_modules(simspec), "plant") == []


def test_the_offboard_wind_check_is_the_plants_grammar():
    from plant.physics import wind as plant_wind  # the test may import both; the offboard process may not

    from unicontrol_offboard.missions import wind_spec

    assert wind_spec.parse_wind is plant_wind.parse_wind is simspec.parse_wind
    assert wind_spec.WindSpecError is plant_wind.WindSpecError
