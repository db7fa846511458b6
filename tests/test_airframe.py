"""Airframe files: every value has unit and source; malformed files name the file and the key."""

import math
import re
from pathlib import Path

import pytest

from unicontrol_offboard.airframe import AIRFRAMES_DIR, KINDS, AirframeError, load_airframe
from unicontrol_offboard.frames import GRAVITY_M_S2

QUAD = (AIRFRAMES_DIR / "quadrotor.toml").read_text()


@pytest.mark.parametrize("name", KINDS)
def test_all_airframes_load(name):
    af = load_airframe(name)
    assert af.kind == name and af.fc_max_n > af.weight_n  # thrust:weight > 1
    assert len(af.outputs) == len(af.rotors) + len(af.surfaces) + (1 if af.flapper else 0)


def test_table_values():
    q = load_airframe("quadrotor")
    assert q.mass_kg == 1.02 and q.thrust_to_weight == 2.9
    assert q.propeller.k_t() == 6.91e-8 and q.propeller.k_q() == 1.12e-9
    assert [r.position_m for r in q.rotors][0] == (0.1626, 0.1626, 0.0)
    assert q.propeller.max_rpm == pytest.approx(math.sqrt(2.9 * 1.02 * GRAVITY_M_S2 / 4 / 6.91e-8))
    f = load_airframe("agile_fixed_wing")
    assert f.propeller.k_t(0.5) == pytest.approx((-1.439 * 0.25 - 2.212 * 0.5 + 2.245) * 1e-7)
    assert [s.c for s in f.surfaces] == [1.0665e-4, 4.0034e-4, 4.4899e-4]


def test_every_value_names_a_source():
    for path in AIRFRAMES_DIR.glob("*.toml"):
        for line in path.read_text().splitlines():
            if "value =" in line:
                assert re.search(r'source = "[^"]+"', line), f"{path.name}: {line}"


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "broken.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("mutate,key", [
    (lambda s: s.replace('mass = { value = 1.02, unit = "kg", source = "Table 2" }\n', ""), "body.mass"),
    (lambda s: s.replace('unit = "kg", source = "Table 2"', 'unit = "g", source = "Table 2"'), "body.mass.unit"),
    (lambda s: s.replace("value = 1.02", 'value = "heavy"'), "body.mass.value"),
    (lambda s: s.replace("value = 1.02", "value = -1.0"), "body.mass.value"),
    (lambda s: s.replace("[body]\n", "[body]\ncolour = 3\n"), "body.colour"),
    (lambda s: s.replace('K_pp = { value = 0.08, unit = "rad/m", source = "Table 3 (quadrotor)" }', 'K_pp = { value = 0.08, unit = "rad/m" }'), "gains.K_pp.source"),
    (lambda s: s.replace("spin = 1\n", "spin = 0\n", 1), "rotor[2].spin"),
    (lambda s: s.replace('order = ["motor1", "motor2", "motor3", "motor4"]', 'order = ["motor1", "motor2"]'), "outputs.order"),
    (lambda s: s.replace("[aero]", "[aero\n"), "<syntax>"),
])
def test_bad_file_names_file_and_key(tmp_path, mutate, key):
    p = write(tmp_path, mutate(QUAD))
    with pytest.raises(AirframeError) as ei:
        load_airframe(p)
    assert ei.value.key == key, str(ei.value)
    assert str(p) in str(ei.value)


FW = (AIRFRAMES_DIR / "agile_fixed_wing.toml").read_text()


@pytest.mark.parametrize("mutate, key", [  # arrays of tables of the wrong shape (a TypeError before)
    (lambda s: "rotor = 4\n" + s.replace("[[rotor]]", "[old_rotor]"), "rotor"),
    (lambda s: "surface = 2.5\n" + s.replace("[[surface]]", "[[old_surface]]").replace("[[surface.force]]",
                                                                                       "[[old_surface.force]]"),
     "surface"),
    (lambda s: s.replace("[[surface]]\n", "[[surface]]\nforce = true\n", 1).replace("[[surface.force]]",
                                                                                      "[[surface.lift]]", 2),
     "surface[0].force"),
])
def test_an_array_of_tables_of_the_wrong_shape_names_its_key(tmp_path, mutate, key):
    p = write(tmp_path, mutate(FW))
    with pytest.raises(AirframeError) as ei:
        load_airframe(p)
    assert ei.value.key == key and "expected an array of tables" in ei.value.problem, str(ei.value)


def test_unknown_airframe_lists_known():
    with pytest.raises(AirframeError, match="quadrotor"):
        load_airframe("no_such_airframe")
