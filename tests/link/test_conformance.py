"""The MAVLink session through the vehicle-link conformance checks (``conformance.py``), against the real
software Pixhawk started as the runner starts it (``SilPlant``: quadrotor on the ground, lockstep, frozen
start). The DDS link goes through the same checks."""

import json

import pytest

from unicontrol_offboard.link import Session
from unicontrol_offboard.runner.sil import SilPlant

from .conformance import Conformance


@pytest.fixture
def mavlink_vehicle(tmp_path):
    """``(open_link, plant)``: every link listens on the same loopback port, the plant sends there."""
    first = Session.open("udp://127.0.0.1:0", control_rate_hz=200.0)
    port = first.transport.local_address[1]
    links = [first]

    def open_link():
        link = links.pop() if links else Session.open(f"udp://127.0.0.1:{port}", control_rate_hz=200.0)
        return link

    plant = SilPlant("quadrotor", port, seed=1, wind="none", initial="ground", sets={},
                     log_path=tmp_path / "plant.log").start()
    try:
        yield open_link, plant
    finally:
        first.close()
        plant.stop()


def _plant_stats(plant: SilPlant) -> dict:
    lines = [l for l in plant.log_path.read_text().splitlines() if l.startswith("STATS ")]
    return json.loads(lines[-1][len("STATS "):]) if lines else {}


def test_mavlink_session_conforms(mavlink_vehicle):
    open_link, plant = mavlink_vehicle
    c = Conformance(open_link=open_link, open_silent_link=lambda: Session.open("udp://127.0.0.1:0"), n_controls=4)
    c.check_no_vehicle()
    facts = c.check_life_cycle()
    c.check_offboard_loss()
    assert plant.stop() is not None
    c.check_vehicle_counters(_plant_stats(plant), facts)
