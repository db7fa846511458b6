"""The plant takes its own parameters from its JSBSim model, never from the controller's airframe files
(airframes/*.toml): no plant module imports a TOML reader, and a software Pixhawk built and flown for
each airframe — Hold and Land included — opens no airframes/*.toml (an audit hook on every ``open``).
The figures it uses instead are the model's ``pixhawk/*`` properties (plant/pixhawk/airframe.py)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from plant.physics.model_check import PlantModelError
from plant.physics.model import MODEL_ROOT, Plant, PlantConfig
from plant.pixhawk.airframe import from_model
from tests.import_scan import imports

ROOT = Path(__file__).resolve().parents[2]


def test_no_plant_module_imports_a_toml_reader():
    files = sorted((ROOT / "plant").rglob("*.py"))
    bad = [f"{f.relative_to(ROOT)}:{line} imports {mod}" for f in files for line, mod in imports(f)
           if mod.split(".")[0] in ("tomllib", "tomli", "toml")]
    assert not bad, bad


def test_flying_the_software_pixhawk_opens_no_airframe_toml():
    code = r'''
import json, sys
opened = []
sys.addaudithook(lambda event, args: opened.append(str(args[0])) if event == "open" and args else None)
from plant.physics.model import Plant, PlantConfig
from plant.pixhawk.runner import build_software_pixhawk
for af, initial in (("quadrotor", "air:5:0"), ("agile_fixed_wing", "air:30:9")):
    cfg = PlantConfig(airframe=af, initial=initial, seed=2)
    loop = build_software_pixhawk(Plant(cfg), cfg, mavlink_url=None, gcs_url=None, log=lambda s: None)
    for mode in ("HOLD", "LAND"):
        loop.px.commander.select_mode(mode, loop.px.flight.now_us)
        for _ in range(200):
            loop.step()
print(json.dumps(opened))
'''
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    opened = json.loads(out.stdout.strip().splitlines()[-1])
    assert any("jsbsim" in p and p.endswith("quadrotor.xml") for p in opened)  # the hook sees the model files
    tomls = [p for p in opened if p.endswith(".toml")]
    assert not tomls, tomls


def test_the_autopilot_figures_come_from_the_model_and_bad_ones_name_the_file(tmp_path):
    quad = from_model(Plant(PlantConfig(airframe="quadrotor", initial="air:5:0")).info)
    assert (quad.mav_type, quad.kind, quad.mass_kg, len(quad.rotors)) == (2, "multicopter", 1.02, 4)
    assert [r.yaw_sign for r in quad.rotors] == [1, 1, -1, -1]  # Eq. 66
    fw = from_model(Plant(PlantConfig(airframe="agile_fixed_wing", initial="air:30:9")).info)
    assert (fw.mav_type, fw.kind, fw.motors) == (1, "fixed_wing", (0,))
    assert sorted((s.axis, s.output) for s in fw.surfaces) == [(0, 1), (1, 2), (2, 3)]
    import shutil
    shutil.copytree(MODEL_ROOT, tmp_path / "m")
    afile = tmp_path / "m" / "aircraft" / "quadrotor" / "quadrotor.xml"
    afile.write_text(afile.read_text().replace('<property value="2">pixhawk/rotor[2]/output</property>',
                                               '<property value="7">pixhawk/rotor[2]/output</property>'))
    with pytest.raises(PlantModelError) as err:
        from_model(Plant(PlantConfig(airframe="quadrotor", initial="air:5:0", model_root=str(tmp_path / "m"))).info)
    assert "quadrotor.xml" in str(err.value) and "pixhawk/rotor[2]/output" in str(err.value)


def test_airframe_help_names_the_jsbsim_files_the_plant_really_loads(capsys):
    """``--airframe``'s help says where the model comes from; every name it offers is a model the plant
    knows (physics.AIRFRAMES) with its JSBSim file in place, and it points at no airframes/NAME.toml."""
    import re

    from plant.cli import main
    from plant.physics.model import AIRFRAMES

    with pytest.raises(SystemExit):
        main(["--help"])
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps to the terminal's width
    options = text[text.index("show this help message and exit"):]  # past the usage line
    help_text = re.search(r"--airframe AIRFRAME (.*?) --mode", options).group(1)
    assert "airframes/jsbsim/aircraft/NAME/NAME.xml" in help_text
    assert "airframes/NAME.toml" not in help_text
    offered = re.search(r"\(([^)]*)\)", help_text).group(1).split(", ")
    assert sorted(offered) == sorted(AIRFRAMES)
    for name in offered:
        assert (MODEL_ROOT / "aircraft" / name / f"{name}.xml").is_file(), name
