"""``unicontrol-plant --dds`` as a process: the READY line names the domain, namespace and PX4 message set, STATS
carries the DDS face's counters, a ground-station MAVLink link may stay, and bad DDS options are exit 2 naming the
option."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from plant.cli import main
from tests.plant.dds.peer import OffboardPeer, free_domain, stop
from tests.plant.mav_peer import ROOT, MavClient, start_plant


def test_ready_names_domain_namespace_and_set_and_a_gcs_stays_on_mavlink():
    gcs = MavClient()
    domain = free_domain()
    proc, ready = start_plant("--airframe", "quadrotor", "--dds", "--dds-domain", str(domain), "--dds-namespace",
                              "uav_2", "--px4", "1.18", "--gcs", f"udpout:127.0.0.1:{gcs.port}", "--quiet")
    try:
        assert (ready["dds_domain"], ready["dds_namespace"], ready["px4"]) == (str(domain), "uav_2", "1.18")
        assert ready["dds_iface"] == "127.0.0.1" and "mavlink" not in ready  # no offboard MAVLink link
        assert gcs.wait_heartbeat() is not None
        peer = OffboardPeer(domain, "1.18", "uav_2")
        assert peer.status().nav_state == 0 and peer.latest("vehicle_odometry").velocity_frame == 1
    finally:
        stats = stop(proc)
        gcs.close()
    assert stats["dds"]["status_out"] >= 1 and stats["dds"]["odometry_out"] > 0 and "link0" in stats


@pytest.mark.parametrize("args, words", [
    (["--dds", "--dds-domain", "233"], ["--dds-domain", "0 … 232"]),
    (["--dds", "--dds-domain", "x"], ["--dds-domain"]),
    (["--dds", "--dds-namespace", "uav 1"], ["--dds-namespace"]),
    (["--dds", "--px4", "1.13"], ["--px4", "MAVLink"]),
    (["--dds-namespace", "uav_1"], ["--dds-namespace", "needs --dds"]),
    (["--px4", "1.16"], ["--px4", "needs --dds"]),
    (["--dds", "--mode", "hil"], ["--dds", "pixhawk"]),
])
def test_bad_dds_options_exit_2_naming_the_option(args, words, capsys):
    assert main(["--airframe", "quadrotor", *args]) == 2  # refused before anything is built
    out, err = capsys.readouterr()
    assert all(w in err for w in words) and err.startswith("unicontrol-plant: ") and "READY" not in out, err


def test_a_bad_option_from_the_command_line_is_exit_2():
    r = subprocess.run([sys.executable, "-m", "plant", "--airframe", "quadrotor", "--dds", "--dds-domain", "-1"],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--dds-domain" in r.stderr and "Traceback" not in r.stderr


def test_stats_json_is_one_line():
    proc, ready = start_plant("--airframe", "agile_fixed_wing", "--dds", "--dds-domain", str(free_domain()),
                              "--gcs", "none", "--duration", "0.3", "--quiet")
    out, err = proc.communicate(timeout=60)
    rows = [l for l in out.splitlines() if l.startswith("STATS ")]
    assert proc.returncode == 0 and len(rows) == 1 and json.loads(rows[0][6:])["dds"]["grants"] == 0
