"""The embedded SIL is lockstep: one seed reproduces a flight exactly. Two runs of a turbulent fixed-wing
turnaround with the same seed (side by side, each with its own plant on free ports) leave CSV logs that are
equal in every column but the wall-clock latency; another seed gives another flight."""

from __future__ import annotations

from .helpers import finish, read_csv, start_fly

MISSION = "fw_aggressive_turnaround"  # six seconds, every phase of the turnaround, gusts at low airspeed


def _fly_three(tmp_path):
    runs = {"a": ("3",), "b": ("3",), "c": ("4",)}
    procs = {k: start_fly(MISSION, "--wind", "turb:6:4", "--seed", seed, "--log-dir", tmp_path / k)
             for k, (seed,) in runs.items()}
    for p in procs.values():
        res = finish(p)
        assert res.returncode in (0, 1), res.stderr
    return {k: read_csv(tmp_path / k / "flight.csv") for k in runs}


def test_same_seed_same_flight_other_seed_other_flight(tmp_path):
    logs = _fly_three(tmp_path)
    (ha, ra), (hb, rb), (hc, rc) = logs["a"], logs["b"], logs["c"]
    assert ha == hb == hc and len(ra) == len(rb) > 1000
    cols = [c for c in ha if c != "latency_us"]
    differing = {c for x, y in zip(ra, rb) for c in cols if x[c] != y[c]}
    assert not differing, sorted(differing)
    assert any(x["p_e_m"] != y["p_e_m"] for x, y in zip(ra, rc))  # the seed does reach the gusts
