"""``unicontrol check-gains``: Sect. 3.4's conditions for an airframe's gains, as text or JSON, and its exit codes
(the conditions themselves: tests/control/test_gains_check.py)."""

import json
import subprocess
import sys


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "unicontrol_offboard.cli", *args], capture_output=True, text=True)


def test_kpd_0_2_fails_for_quadrotor_exit_1():
    r = run_cli("check-gains", "quadrotor", "--set", "K_pd=0.2")
    assert r.returncode == 1 and "position" in r.stdout


def test_cli_json_and_exit_codes():
    r = run_cli("check-gains", "agile_fixed_wing", "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["passed"] is True and data["airframe"] == "agile_fixed_wing"
    assert len(data["eigenvalues"]["eq51_hover"]) == 6
    r = run_cli("check-gains", "quadrotor", "--set", "K_ap=110,110,22", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["passed"]
    for bad in (["nosuch"], ["quadrotor", "--set", "K_xx=1"], ["quadrotor", "--set", "K_pp=abc"],
                ["quadrotor", "--set", "K_pp"]):
        r = run_cli("check-gains", *bad)
        assert r.returncode == 2, bad
        assert "Traceback" not in r.stderr and "error" in r.stderr


def test_cli_names_the_position_integral_as_outside_the_analysis():
    r = run_cli("check-gains", "quadrotor", "--set", "K_pp=0.12", "--set", "K_pi=0.03")
    assert r.returncode == 0, r.stderr
    assert "K_pi = 0.03" in r.stdout and "outside Sect. 3.4" in r.stdout and "4 s" in r.stdout
    assert "K_pi" not in run_cli("check-gains", "quadrotor").stdout  # the paper's law: no note
    assert json.loads(run_cli("check-gains", "quadrotor", "--set", "K_pi=0.03", "--json").stdout)["K_pi"] == 0.03


def test_output_into_a_closed_pipe_is_quiet():
    """``check-gains … | head -1``: the reader leaves early; the command stops without a traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "unicontrol_offboard.cli", "check-gains", "quadrotor"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
    proc.stdout.close()  # nobody reads: the first write fails with EPIPE
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 141, err
    assert "Traceback" not in err and "BrokenPipe" not in err
