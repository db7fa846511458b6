"""JSBSim model files are validated before JSBSim sees them: broken copies in tmp_path give a
PlantModelError naming the file, and the test process stays alive."""

from __future__ import annotations

import shutil

import pytest

from plant.physics.model_check import PlantModelError, validate_model
from plant.physics.model import MODEL_ROOT, Plant, PlantConfig


@pytest.fixture()
def root(tmp_path):
    dst = tmp_path / "jsbsim"
    shutil.copytree(MODEL_ROOT, dst, ignore=shutil.ignore_patterns("tools", "__pycache__"))
    return dst


def edit(path, old, new, count=1):
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, count))


def load(root, airframe="quadrotor"):
    return Plant(PlantConfig(airframe=airframe, model_root=str(root)))


def test_shipped_models_validate_and_the_copies_load(root):
    for name, n in (("quadrotor", 4), ("agile_fixed_wing", 4)):
        info = validate_model(MODEL_ROOT, name)
        assert len(info.outputs) == n and len(info.files) == 3
        assert load(root, name).output_names == info.outputs


Q, R, O = "quadrotor.xml", "quadrotor_rotors.xml", "quadrotor_outputs.xml"
CASES = [
    # (file relative to root, old, new, file the error must name, what the message must mention)
    ("aircraft/quadrotor/quadrotor.xml", '<emptywt unit="KG">', '<emptywt unit="KGG">', Q, "KGG"),
    ("aircraft/quadrotor/quadrotor.xml", '<spring_coeff unit="N/M">', '<spring_coeff unit="N">', Q, "cannot be converted"),
    ("aircraft/quadrotor/quadrotor.xml", '<location name="CG" unit="M">', '<location name="CG" unit="CM">', Q, "cannot be converted"),
    ("aircraft/quadrotor/quadrotor.xml", "</mass_balance>", "</mass_balanse>", Q, "malformed XML"),
    ("aircraft/quadrotor/quadrotor.xml", '<ixx unit="KG*M2"> 0.008737 </ixx>', '<ixx unit="KG*M2"> 0.0087x </ixx>', Q, "number"),
    ("aircraft/quadrotor/quadrotor.xml", '<system file="quadrotor_rotors"/>', '<system file="quadrotor_rotorz"/>', Q, "quadrotor_rotorz"),
    ("aircraft/quadrotor/quadrotor.xml", "ground_reactions>", "ground_reactionz>", Q, "ground_reactions"),
    ("systems/quadrotor_rotors.xml", "exp>", "expo>", R, "expo"),
    ("systems/quadrotor_rotors.xml", "params/kt-N_rpm2</property><property>params/thrust-scale",
     "params/kt-N_rmp2</property><property>params/thrust-scale", R, "params/kt-N_rmp2"),
    ("systems/quadrotor_outputs.xml", '<channel name="px4_outputs">', '<channel name="outputs">', Q, "px4_outputs"),
    ("systems/quadrotor_outputs.xml", '<fcs_function name="Motor2">', '<fcs_function name="Propeller2">', O, "MotorN"),
    ("systems/quadrotor_outputs.xml", "hil/control[3]</property>", "hil/control[2]</property>", O, "hil/control[3]"),
]


@pytest.mark.parametrize("rel,old,new,named,mention", CASES, ids=[c[4] for c in CASES])
def test_broken_model_file_is_a_plant_model_error_naming_the_file(root, rel, old, new, named, mention):
    edit(root / rel, old, new, count=-1)
    with pytest.raises(PlantModelError) as ei:
        load(root)
    assert ei.value.file.endswith(named), ei.value.file
    assert mention in str(ei.value) and named in str(ei.value)


def test_broken_fixed_wing_table_and_missing_aircraft(root):
    aero = root / "systems" / "agile_fixed_wing_aero.xml"
    edit(aero, "          0.1 0.1429", "          0.05 0.1429")     # CT(J) row 0.1 -> 0.05: still increasing
    assert load(root, "agile_fixed_wing")                            # accepted
    edit(aero, "          0.2 0.1245", "          0.01 0.1245")     # now breakpoints decrease
    with pytest.raises(PlantModelError, match="increase") as ei:
        load(root, "agile_fixed_wing")
    assert ei.value.file.endswith("agile_fixed_wing_aero.xml")
    shutil.rmtree(root / "aircraft" / "quadrotor")
    with pytest.raises(PlantModelError, match="file not found") as ei:
        load(root)
    assert ei.value.file.endswith("quadrotor.xml")
