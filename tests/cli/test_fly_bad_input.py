"""``unicontrol fly`` on bad input: exit 2, a message naming the file and the key (or line), no traceback.

Mission files are broken one way each (a copy of a valid short hover mission); a bad wind spec (``[sil] wind``
or ``--wind``) is refused before anything starts, by the plant's own grammar (simspec/wind.py); SIL options
that only the plant can judge (``--plant-set``) end the run with exit 2 and the plant's own message."""

from __future__ import annotations

import json

import pytest

from unicontrol_offboard.missions.wind_spec import WindSpecError, check_wind_spec

from ..runner.helpers import run_fly, write_mission


def assert_usage_error(proc, *needles):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr + proc.stdout
    for n in needles:
        assert n in proc.stderr, (n, proc.stderr)


@pytest.mark.parametrize("old, new, key", [
    ('wind = "none"', 'wind = "none', "line 9"),  # TOML syntax error: the line
    ("[[segment]]", "[[segment]", "<syntax>"),
    ('control_rate_hz = 200.0', 'control_rate_hz = 200.0\ncolour = "red"', "mission.colour"),  # unknown key
    ("maneuver = true", "maneuver = true\nwobble = 1", "segment[0].wobble"),
    ("seed = 1", 'seed = "one"', "sil.seed"),  # wrong type
    ("duration_s = 1.5", 'duration_s = "long"', "segment[0].duration_s"),
    ("maneuver = true", 'maneuver = "yes"', "segment[0].maneuver"),
    ('airframe = "quadrotor"', 'airframe = "blimp"', "mission.airframe"),  # unknown airframe
    ("max = 2.0", "most = 2.0", "criterion[0]"),
    ('wind = "none"', 'wind = "gale:9"', "sil.wind"),  # a wind spec the plant would refuse
    ('wind = "none"', 'wind = "turb:3:9"', "sil.wind"),  # severity out of 0..7
])
def test_malformed_mission_exit_2_names_file_and_key(tmp_path, old, new, key):
    good = write_mission(tmp_path / "m.toml").read_text()
    assert old in good
    bad = tmp_path / "bad.toml"
    bad.write_text(good.replace(old, new, 1))
    proc = run_fly(bad, "--log-dir", tmp_path / "out", "--timeout", "5")
    assert_usage_error(proc, str(bad), key)
    if key == "mission.airframe":
        assert "blimp" in proc.stderr
    if key == "sil.wind":
        assert new.split('"')[1] in proc.stderr  # the bad term itself
    assert not (tmp_path / "out").exists()  # nothing was started


def test_missing_mission_file(tmp_path):
    proc = run_fly(tmp_path / "nope.toml", "--log-dir", tmp_path / "out")
    assert_usage_error(proc, "nope.toml", "no such mission file")


@pytest.mark.parametrize("spec", ["gale", "turb:x", "steady:1:2", "gust:2:0", "turb:3+turb:4"])
def test_bad_wind_option_exit_2_names_wind_and_starts_nothing(tmp_path, spec):
    mission = write_mission(tmp_path / "m.toml")
    proc = run_fly(mission, "--log-dir", tmp_path / "out", "--timeout", "30", "--wind", spec)
    assert_usage_error(proc, "--wind", repr(spec))
    assert "SIL plant" not in proc.stderr  # refused by fly itself, not by a plant that started and exited
    assert not (tmp_path / "out").exists()


GOOD_WIND = ["none", "", "  Calm ", "steady:3:0:0", "STEADY: 0 : 4 : 0", "turb:3", "turb:6:4", "turb:0:0:4",
             "turb:3:2.0:3.7", "gust:2", "gust:2:5:1", "gust:0", "steady:3:0:0+turb:6+gust:2", "turb:3+steady:1:1:1"]
BAD_WIND = ["gale", "steady", "steady:1:2", "steady:1:2:3:4", "steady:a:0:0", "steady:inf:0:0", "turb:nan",
            "turb:-1", "turb:3:8", "turb:3:2.5", "turb:3:-1", "turb:3:3:5", "turb:3:3:3:3", "gust:-1", "gust:2:0",
            "gust:2:5:0", "gust:2:-5", "turb:3+turb:4", "steady:1:0:0+steady:2:0:0", "turb:3+", "+", "none+turb:3"]


@pytest.mark.parametrize("spec", GOOD_WIND + BAD_WIND)
def test_the_wind_check_is_the_plants_parser(spec):
    """The offboard check is the plant's grammar (simspec/wind.py, which the plant parses with): it accepts
    exactly the good specs."""
    try:
        check_wind_spec(spec)
        ok = True
    except WindSpecError as exc:
        ok = False
        assert str(exc).startswith(("wind term", "unknown wind term")) or "given twice" in str(exc), str(exc)
    assert ok == (spec in GOOD_WIND)


@pytest.mark.parametrize("args, needle", [
    (["--plant-set", "nonsense=1"], "nonsense"),
    (["--plant-set", "thrust_scale=abc"], "thrust_scale"),
    (["--plant-set", "thrust_scale"], "NAME=VALUE"),  # refused by the command line itself
    (["--rate", "5"], "--rate"),
])
def test_bad_sil_option_exit_2_with_the_reason(tmp_path, args, needle):
    mission = write_mission(tmp_path / "m.toml")
    proc = run_fly(mission, "--log-dir", tmp_path / "out", "--timeout", "30", *args)
    assert_usage_error(proc, needle)
    if (tmp_path / "out" / "report.json").exists():
        r = json.loads((tmp_path / "out" / "report.json").read_text())
        assert r["completed"] is False and needle in r["abort_reason"]


@pytest.mark.parametrize("opt", [["--wind", "turb:3"], ["--plant-set", "thrust_scale=0.9"], ["--seed", "3"],
                                 ["--realtime"]])
def test_sil_options_with_connect_are_refused(tmp_path, opt):
    """They would be silently ignored on a real vehicle: refuse before talking to it."""
    mission = write_mission(tmp_path / "m.toml")
    proc = run_fly(mission, "--connect", "udpout:127.0.0.1:9", "--yes", "--log-dir", tmp_path / "out", *opt)
    assert_usage_error(proc, opt[0], "--connect")
    assert not (tmp_path / "out").exists()
