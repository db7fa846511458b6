"""Hover in a steady wind against the embedded SIL (JSBSim wind, rotor drag): the paper's PD law keeps a
steady offset; the optional position integral (missions/quad_hover_wind.toml, K_pi) takes it away."""

from __future__ import annotations

import re

import pytest

from .helpers import finish, read_report, start_fly

ROOT_MISSION = "missions/quad_hover_wind.toml"


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    from pathlib import Path
    base = tmp_path_factory.mktemp("wind")
    src = (Path(__file__).resolve().parents[2] / ROOT_MISSION).read_text(encoding="utf-8")
    pd = base / "pd.toml"
    pd.write_text(re.sub(r"(?m)^K_pi = .*$", "K_pi = 0.0", src).replace('"quad_hover_wind"', '"t_hover_wind_pd"'))
    procs = {"pid": start_fly(Path(__file__).resolve().parents[2] / ROOT_MISSION, "--wind", "steady:2:0:0",
                              "--log-dir", base / "pid"),
             "pd": start_fly(pd, "--wind", "steady:2:0:0", "--log-dir", base / "pd")}
    out = {}
    for k, p in procs.items():
        res = finish(p)
        assert res.returncode in (0, 1), res.stderr
        out[k] = read_report(base / k)
    return out


def test_pd_law_holds_a_steady_offset_downwind(flights):
    m = flights["pd"]["metrics"]
    assert m["final_position_error_m"] > 0.5 and m["max_position_error_m"] > 0.5


def test_position_integral_holds_the_hover_point(flights):
    r = flights["pid"]
    assert r["passed"], r["criteria"]
    assert r["metrics"]["final_position_error_m"] < 0.1
    assert r["metrics"]["max_position_error_m"] < 0.25 * flights["pd"]["metrics"]["max_position_error_m"]
