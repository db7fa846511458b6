"""``unicontrol plot RUN``: a flight's figures from its CSV log, after the fact (runner/csvlog.read_log).

One short SIL hover is flown; its log read back must give the very metrics its report holds (they were
computed from the in-memory log, so the CSV round trip loses nothing), and ``plot`` must draw from it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from unicontrol_offboard.missions.metrics import compute_metrics
from unicontrol_offboard.runner.csvlog import LogFormatError, read_log
from unicontrol_offboard.runner.report import force_axis

from ..runner.helpers import ROOT, env, read_report, run_fly, write_mission


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    base = tmp_path_factory.mktemp("replot")
    proc = run_fly(write_mission(base / "m.toml", name="t_replot", duration_s=0.6), "--log-dir", base / "run")
    assert proc.returncode == 0, proc.stderr
    return base / "run"


def plot(*args):
    return subprocess.run([sys.executable, "-m", "unicontrol_offboard", "plot", *map(str, args)], cwd=ROOT, env=env(),
                          capture_output=True, text=True, timeout=120)


def test_the_log_read_back_gives_the_reports_metrics(flown):
    outputs, arrays = read_log(flown / "flight.csv")
    assert outputs == ("motor1", "motor2", "motor3", "motor4")
    report = read_report(flown)
    metrics = compute_metrics(arrays, "hover", force_axis("quadrotor"))  # the CSV and the airframe's thrust axis
    again = json.loads(json.dumps(metrics, allow_nan=True).replace("NaN", "null"))
    assert again == report["metrics"]
    assert arrays["maneuver"].any() and arrays["u"].shape == (len(arrays["t"]), 4)


def test_plot_draws_the_three_figures_next_to_the_log_or_elsewhere(flown, tmp_path):
    proc = plot(flown)
    assert proc.returncode == 0, proc.stderr
    names = ("position.png", "attitude.png", "actuators.png")
    for n in names:
        assert (flown / n).stat().st_size > 10_000
        assert str(flown / n) in proc.stdout
    proc = plot(flown / "flight.csv", "--out", tmp_path / "figs")
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == sorted(names)


def test_not_a_flight_log_exits_2_naming_what_is_wrong(flown, tmp_path):
    text = (flown / "flight.csv").read_text(encoding="utf-8").splitlines()
    (tmp_path / "nocol.csv").write_text(text[0].replace("q0,", "qa,") + "\n" + "\n".join(text[1:]) + "\n")
    (tmp_path / "badrow.csv").write_text("\n".join(text[:5] + [text[5].replace(",", ",x", 1)] + text[6:]) + "\n")
    for name, words in (("nocol.csv", "no column 'q0'"), ("badrow.csv", "is not a number"), ("none.csv", "no such")):
        proc = plot(tmp_path / name)
        assert proc.returncode == 2 and words in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    with pytest.raises(LogFormatError, match="data row"):
        read_log(tmp_path / "badrow.csv")
