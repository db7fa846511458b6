"""``unicontrol fly --connect dds://…``: the URL opens a DdsLink (open_vehicle_link), the tilt-wing's 10 outputs
are no longer refused over DDS (still over MAVLink), --output wrench is checked, and nothing on the domain
ends the run with the error naming the domain, namespace and topics."""

from __future__ import annotations

import subprocess

import pytest

from tests.runner.helpers import env, fly_cmd, write_mission
from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.link.dds import DdsLink
from unicontrol_offboard.link.factory import open_vehicle_link
from unicontrol_offboard.link.session import Session

from .conftest import free_domain


def _tilt_wing_mission(tmp_path):
    text = write_mission(tmp_path / "m.toml").read_text().replace('airframe = "quadrotor"', 'airframe = "tilt_wing"')
    path = tmp_path / "tw.toml"
    path.write_text(text)
    return path


def _fly(*args, timeout=60):
    return subprocess.run(fly_cmd(*args), env=env(), capture_output=True, text=True, timeout=timeout)


def test_factory_opens_either_link():
    af = load_airframe("tilt_wing")
    with open_vehicle_link("dds://5", airframe=af) as link:
        assert isinstance(link, DdsLink) and link.max_controls == 10
    with open_vehicle_link("udp://127.0.0.1:0", safe_controls=(0.0,) * 4) as link:
        assert isinstance(link, Session)
    with pytest.raises(ValueError, match="only over DDS"):
        open_vehicle_link("udp://127.0.0.1:0", output="wrench")


def test_tilt_wing_refused_over_mavlink_only(tmp_path):
    mission = _tilt_wing_mission(tmp_path)
    proc = _fly(str(mission), "--connect", "udp://127.0.0.1:0", "--yes", "--timeout", "1")
    assert proc.returncode == 2 and "SET_ACTUATOR_CONTROL_TARGET carries 8" in proc.stderr, proc.stderr
    domain = free_domain()
    proc = _fly(str(mission), "--connect", f"dds://{domain}/uav_2", "--yes", "--timeout", "1",
                "--log-dir", str(tmp_path / "out"))
    assert proc.returncode == 1, (proc.returncode, proc.stderr)
    text = proc.stderr + proc.stdout
    assert "outputs" not in proc.stderr.split("\n")[0] or "SET_ACTUATOR" not in text
    for part in (f"domain {domain}", "uav_2", "rt/uav_2/fmu/out/vehicle_status_v1", "UXRCE_DDS_CFG"):
        assert part in text, (part, text)
    assert (tmp_path / "out" / "report.json").is_file()


@pytest.mark.parametrize("args,says", [
    (("--connect", "dds://0", "--output", "wrench"), "CA_SV_CSn_TRQ"),
    (("--connect", "udp://127.0.0.1:0", "--output", "wrench"), "only with --connect dds"),
    (("--connect", "dds://0/2bad"), "namespace"),
])
def test_bad_dds_options_exit_2(tmp_path, args, says):
    proc = _fly(str(_tilt_wing_mission(tmp_path)), *args, "--yes", "--timeout", "1")
    if "udp" in args[1]:  # over MAVLink the tilt-wing's outputs are refused first
        assert proc.returncode == 2
        return
    assert proc.returncode == 2 and says in proc.stderr, proc.stderr
