"""``unicontrol allocate``: output, JSON shape, exit codes."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.cli import main

from ..allocation.conftest import KINDS, airframe, hover_rpm, weight

REPO = Path(__file__).resolve().parents[2]


def run_json(capsys, *argv):
    rc = main(["allocate", *argv, "--json"])
    out = capsys.readouterr().out
    assert rc == 0
    return json.loads(out)  # exactly one object


@pytest.mark.parametrize("kind", KINDS)
def test_json_shape_and_order(capsys, kind):
    af = airframe(kind)
    f = 0.9 * weight(af)
    obj = run_json(capsys, kind, "--force", repr(f), "--moment", "0", "0", "0")
    assert list(obj) == ["airframe", "actuators", "commanded", "achieved", "saturated"]
    assert obj["airframe"] == af.name
    assert [a["name"] for a in obj["actuators"]] == list(af.outputs)
    for a in obj["actuators"]:
        assert set(a) == {"name", "value", "unit", "normalized"}
        assert a["unit"] in ("RPM", "deg", "Hz") and math.isfinite(a["value"])
    assert obj["commanded"] == {"force": f, "moment": [0.0, 0.0, 0.0]}
    assert obj["achieved"]["force"] == pytest.approx(f)
    assert obj["saturated"] is False


def test_quadrotor_hover_values(capsys):
    af = airframe("quadrotor")
    obj = run_json(capsys, "quadrotor", "--force", repr(weight(af)), "--moment", "0", "0", "0")
    for a in obj["actuators"]:
        assert a["value"] == pytest.approx(hover_rpm(af))
        p = af.propeller
        assert a["normalized"] == pytest.approx((hover_rpm(af) - p.idle_rpm) / (p.max_rpm - p.idle_rpm))


def test_matches_library_steady_state_with_airspeed_and_tilt(capsys):
    af = airframe("tilt_wing")
    obj = run_json(capsys, "tilt_wing", "--force", "6000", "--moment", "100", "-200", "300",
                   "--airspeed", "25", "--tilt-deg", "30")
    alloc = make_allocator(af)
    alloc.set_tilt(math.radians(30.0))
    v_b = tuple(25.0 * c for c in alloc.force_axis_b)
    res = alloc.steady_state(6000.0, (100.0, -200.0, 300.0), v_b)
    assert [a["value"] for a in obj["actuators"]] == pytest.approx(list(res.signals))
    assert obj["achieved"]["moment"] == pytest.approx([100.0, -200.0, 300.0])


def test_fixed_wing_reports_raised_thrust(capsys):
    obj = run_json(capsys, "agile_fixed_wing", "--force", "2", "--moment", "0.3", "0", "0")
    assert obj["achieved"]["force"] > obj["commanded"]["force"]
    assert obj["achieved"]["moment"][0] == pytest.approx(0.3)
    assert obj["saturated"] is True  # aileron held at its limit
    assert obj["actuators"][1]["normalized"] == pytest.approx(-1.0)


def test_text_output(capsys):
    assert main(["allocate", "quadrotor", "--force", "10", "--moment", "0", "0", "5"]) == 0
    out = capsys.readouterr().out
    assert "motor1" in out and "achieved" in out and "saturated: yes" in out


@pytest.mark.parametrize("argv", [
    ["nosuch", "--force", "1", "--moment", "0", "0", "0"],
    ["quadrotor", "--force", "nan", "--moment", "0", "0", "0"],
    ["quadrotor", "--force", "1", "--moment", "0", "inf", "0"],
    ["quadrotor", "--force", "-1", "--moment", "0", "0", "0"],
    ["quadrotor", "--force", "1", "--moment", "0", "0", "0", "--tilt-deg", "10"],
    ["tilt_wing", "--force", "1", "--moment", "0", "0", "0", "--tilt-deg", "95"],
])
def test_bad_input_exit_2_with_message(capsys, argv):
    assert main(["allocate", *argv]) == 2
    err = capsys.readouterr().err
    assert "error" in err and "Traceback" not in err


def test_subprocess_entry_point():
    proc = subprocess.run([sys.executable, "-m", "unicontrol_offboard.cli", "allocate", "quadrotor", "--force", "10",
                           "--moment", "0.1", "0", "0", "--json"], capture_output=True, text=True, cwd=REPO,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    obj = json.loads(proc.stdout)
    assert obj["achieved"]["moment"][0] == pytest.approx(0.1)
    bad = subprocess.run([sys.executable, "-m", "unicontrol_offboard.cli", "allocate", "quadrotor", "--moment", "0"],
                         capture_output=True, text=True, cwd=REPO, timeout=60)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr


def test_issue15_cases(capsys):
    """The three commands of issue 15 §1: no raise without saturation (the throttle sits at idle), the
    high-advance-ratio throttle whose thrust at its own J is the command, the tailsitter's in-limit split."""
    fw = run_json(capsys, "agile_fixed_wing", "--force", "0.4", "--moment", "0", "1.0", "0")
    assert [a["value"] for a in fw["actuators"]] == pytest.approx([1716.0, 0.0, -32.5318, 0.0], abs=1e-3)
    assert fw["achieved"]["force"] == pytest.approx(0.661075272, rel=1e-9)
    hi_j = run_json(capsys, "agile_fixed_wing", "--force", "1.708", "--moment", "0", "0", "0", "--airspeed", "9.58")
    p = airframe("agile_fixed_wing").propeller
    rpm = hi_j["actuators"][0]["value"]
    j = 9.58 / (2.0 * p.radius_m * rpm / 60.0)
    assert p.k_t(j) * rpm * rpm == pytest.approx(1.708, rel=1e-9) and j < p.j_max
    ts = run_json(capsys, "tailsitter", "--force", "7.5704", "--moment", "-0.3754", "0.2132", "0.6909",
                  "--airspeed", "10.4348")
    assert ts["saturated"] is False
    assert [a["value"] for a in ts["actuators"]] == pytest.approx([11034.67, 5444.63, 23.973, 19.775], abs=0.01)
    assert ts["achieved"]["moment"] == pytest.approx([-0.3754, 0.2132, 0.6909], rel=1e-9)
