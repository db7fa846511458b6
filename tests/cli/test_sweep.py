"""``unicontrol sweep``: the seed-spec parser, and real sweeps of quad_hover (the shortest mission) against the
embedded SIL — the JSON holds each flight's own report values, bad input exits 2, a failing criterion exits 1,
a flight stopped before it leaves a report is listed as a failure."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from unicontrol_offboard.cli import UsageError
from unicontrol_offboard.cli.sweep import parse_seeds

from ..runner.helpers import FLY_TIMEOUT_S, ROOT, env, read_report


def run_sweep(*args, extra_env: dict | None = None) -> subprocess.CompletedProcess:
    e = env()
    e.update(extra_env or {})
    return subprocess.run([sys.executable, "-m", "unicontrol_offboard", "sweep", *map(str, args)], cwd=ROOT, env=e,
                          stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=3 * FLY_TIMEOUT_S)


@pytest.mark.parametrize("spec, seeds", [
    ("8", list(range(1, 9))), ("1", [1]), ("1-8", list(range(1, 9))), ("3-5", [3, 4, 5]), ("4-4", [4]),
    ("1,3,5", [1, 3, 5]), ("5,1,3", [1, 3, 5]), (" 2 , 7 ", [2, 7]), ("1-3,10", [1, 2, 3, 10]), ("0-2", [0, 1, 2]),
])
def test_seed_spec_good(spec, seeds):
    assert parse_seeds(spec) == seeds


@pytest.mark.parametrize("spec", ["", "0", "a", "1-", "-3", "5-2", "1,,2", "1,x", "1.5", "1-3,2", "1,1", "1-2-3"])
def test_seed_spec_bad_names_the_option(spec):
    with pytest.raises(UsageError, match="--seeds"):
        parse_seeds(spec)


def test_sweep_json_holds_each_flights_own_report_values(tmp_path):
    logs, out = tmp_path / "logs", tmp_path / "sweep.json"
    proc = run_sweep("quad_hover", "--seeds", "1-2", "--log-dir", logs, "--json", out, "--gain", "hover:K_pi=0.02")
    assert "Traceback" not in proc.stderr, proc.stderr
    data = json.loads(out.read_text())
    s = data["missions"]["quad_hover"]
    assert data["seeds"] == s["seeds"] == [1, 2]
    assert data["gains"] == s["gain_overrides"] == ["hover:K_pi=0.02"]
    reports = {seed: read_report(logs / f"quad_hover-s{seed}") for seed in (1, 2)}
    for seed, rep in reports.items():
        assert rep["sil"]["seed"] == seed  # each flight really flew its own seed
        assert rep["gains"]["overrides"] == ["hover:K_pi=0.02"]  # ... and the sweep's --gain
        assert rep["gains"]["segments"]["hover"]["K_pi"] == 0.02
        assert s["flights"][str(seed)]["realtime_factor"] == rep["realtime_factor"]
    assert [r["name"] for r in s["criteria"]] == [c["name"] for c in reports[1]["criteria"]]
    for row in s["criteria"]:
        own = {seed: next(c for c in rep["criteria"] if c["name"] == row["name"]) for seed, rep in reports.items()}
        assert row["values"] == {str(seed): c["value"] for seed, c in own.items()}
        assert row["passed"] == sum(c["passed"] for c in own.values())
        assert row["min"] == min(row["values"].values()) and row["max"] == max(row["values"].values())
        assert row["worst_seed"] == max(own, key=lambda k: own[k]["value"])  # all criteria here are "max"
        assert f"{row['passed']}/2" in next(ln for ln in proc.stdout.splitlines() if ln.strip().startswith(row["name"]))
    all_passed = all(rep["passed"] for rep in reports.values())
    assert s["seeds_passed"] == sum(rep["passed"] for rep in reports.values())
    assert f"all criteria passed: {s['seeds_passed']}/2 seeds" in proc.stdout
    assert proc.returncode == (0 if all_passed else 1), proc.stderr


@pytest.mark.parametrize("args, needle", [
    (["quad_hover", "--seeds", "3-1"], "--seeds"),
    (["quad_hover", "--seeds", "two"], "--seeds"),
    (["quad_hover", "--seeds", "2", "--jobs", "0"], "--jobs"),
    (["quad_hover", "--seeds", "2", "--plant-set", "thrust_scale"], "NAME=VALUE"),
    (["quad_hover", "--seeds", "2", "--wind", "gale:9"], "--wind"),
    (["quad_hover", "--seeds", "2", "--gain", "hover:K_pp=-1"], "--gain"),
    (["quad_hover", "--seeds", "2", "--gain", "climb:K_pp=1"], "no mission given has a segment 'climb'"),
])
def test_bad_option_exit_2(tmp_path, args, needle):
    proc = run_sweep(*args, "--log-dir", tmp_path / "logs")
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert needle in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "logs").exists()  # nothing was flown


def test_unknown_mission_exit_2_with_the_fly_commands_error(tmp_path):
    proc = run_sweep("quad_hover", "no_such_mission", "--seeds", "2", "--log-dir", tmp_path / "logs")
    fly = subprocess.run([sys.executable, "-m", "unicontrol_offboard", "fly", "no_such_mission"], cwd=ROOT, env=env(),
                         stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=FLY_TIMEOUT_S)
    assert proc.returncode == fly.returncode == 2
    assert "no_such_mission" in proc.stderr and proc.stderr == fly.stderr
    assert not (tmp_path / "logs").exists()


def test_plant_refusal_exit_2_with_the_plants_reason(tmp_path):
    proc = run_sweep("quad_hover", "--seeds", "1", "--wind", "gale", "--log-dir", tmp_path / "logs")
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "gale" in proc.stderr.splitlines()[-1] and "Traceback" not in proc.stderr


def test_failing_criterion_exit_1_and_reported(tmp_path):
    """20 % less thrust than the controller's model: the PD height law sags ~0.35 m below the reference (no
    integral on position), so the 0.1 m position criterion fails while the attitude criteria still pass.
    Without --log-dir the flights go to a temporary directory that is removed afterwards."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    out = tmp_path / "sweep.json"
    proc = run_sweep("quad_hover", "--seeds", "2", "--plant-set", "thrust_scale=0.8", "--json", out,
                     extra_env={"TMPDIR": str(tmp)})
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    s = json.loads(out.read_text())["missions"]["quad_hover"]
    rows = {r["name"]: r for r in s["criteria"]}
    pos = rows["max_position_error_m"]
    assert pos["passed"] == 0 and all(v > pos["limit"] for v in pos["values"].values())
    assert s["seeds_passed"] == 0
    line = next(ln for ln in proc.stdout.splitlines() if ln.strip().startswith("max_position_error_m"))
    assert "0/2" in line
    assert "all criteria passed: 0/2 seeds" in proc.stdout
    assert not any(fl["crashed"] for fl in s["flights"].values())  # failed on the criterion, not a crash
    assert list(tmp.iterdir()) == []  # the temporary log directory is gone


def test_flight_without_report_is_a_listed_failure(tmp_path):
    """A flight stopped before it can write its report (a tiny --flight-timeout) counts as failed and is listed
    with its exit code."""
    out = tmp_path / "sweep.json"
    proc = run_sweep("quad_hover", "--seeds", "1", "--flight-timeout", "0.2", "--log-dir", tmp_path / "logs",
                     "--json", out)
    assert proc.returncode == 1, (proc.stdout, proc.stderr)
    s = json.loads(out.read_text())["missions"]["quad_hover"]
    fl = s["flights"]["1"]
    assert all(r["no_value"] == [1] and r["passed"] == 0 and r["median"] is None for r in s["criteria"])
    assert fl["crashed"] and not fl["passed"] and fl["exit_code"] != 0
    assert f"seed 1: crashed or no report, exit {fl['exit_code']}: stopped after 0.2 s wall" in proc.stdout
    assert "0/1" in proc.stdout


def test_a_segment_gain_goes_to_the_missions_that_have_that_segment():
    from unicontrol_offboard.cli.sweep import gains_for

    items = ["K_ad=16", "harrier:K_pi=0.2", " harrier : K_pd=0.1", "hover:K_pi=0.02"]
    assert gains_for(["level", "harrier", "exit"], items) == ["K_ad=16", "harrier:K_pi=0.2", " harrier : K_pd=0.1"]
    assert gains_for(["takeoff", "settle", "hover"], items) == ["K_ad=16", "hover:K_pi=0.02"]
