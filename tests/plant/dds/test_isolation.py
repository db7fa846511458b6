"""Vehicles side by side (two processes each, real Cyclone participants on loopback): the v1.14 vehicle the offboard
side must refuse, domains and namespaces that do not see each other, and lockstep reproducibility — two plants
with one seed, flown by the same script, publish the same odometry to the bit."""

from __future__ import annotations

import struct

import pytest

from px4dds.discovery import NoVehicleError, UnsupportedVehicleError, wait_for_vehicle
from px4dds.types.constants import CmdResult, VehicleCmd

from tests.plant.dds.peer import OffboardPeer, dds_plant, free_domain, stop


def test_the_v1_14_vehicle_has_no_actuator_topics_and_is_refused_by_detection():
    with dds_plant(px4="1.14") as (proc, ready):
        assert ready["px4"] == "1.14"
        peer = OffboardPeer(int(ready["dds_domain"]), "1.14")
        with pytest.raises(UnsupportedVehicleError, match="v1.14|1.14"):
            wait_for_vehicle(peer.participant, peer.ms, None, timeout_s=10.0)
        assert "actuator_motors" not in peer.w and peer.latest("vehicle_odometry").pose_frame == 1
        stats = stop(proc)
    assert stats["dds"]["motors"] == 0 and stats["dds"]["odometry_out"] > 0


def _fly(peer) -> list[bytes]:
    """A fixed script: arm, stream, OFFBOARD, climb, turn; the odometry it saw, as bytes."""
    peer.first_odometry()
    out = [peer.step((0.0,) * 4) for _ in range(5)]
    assert peer.command(VehicleCmd.COMPONENT_ARM_DISARM, 1).result == CmdResult.ACCEPTED
    out += peer.steps(210)
    assert peer.command(VehicleCmd.DO_SET_MODE, 1, 6, 0).result == CmdResult.ACCEPTED
    out += peer.steps(150, (0.64, 0.64, 0.6, 0.6))
    return [struct.pack("<QQ3f4f3f3f", o.timestamp, o.timestamp_sample, *o.position, *o.q, *o.velocity,
                        *o.angular_velocity) for o in out]


def test_two_plants_side_by_side_are_isolated_and_one_seed_flies_the_same_to_the_bit():
    da, db = free_domain(), free_domain()
    with dds_plant(domain=da, namespace="uav_1", seed=21) as (pa, ra), \
            dds_plant(domain=db, namespace="uav_1", seed=21) as (pb, rb):
        a, b = OffboardPeer(da, namespace="uav_1"), OffboardPeer(db, namespace="uav_1")
        for peer in (a, b):
            det = wait_for_vehicle(peer.participant, peer.ms, "uav_1", timeout_s=10.0)
            assert det.ok  # one vehicle per domain: one vehicle_status writer, no mixed versions
            assert len(peer.r["vehicle_odometry"].get_matched_publications()) == 1
        with pytest.raises(NoVehicleError, match="uav_2"):  # another namespace on the same domain: nobody
            wait_for_vehicle(a.participant, a.ms, "uav_2", timeout_s=1.5)
        flight_a = _fly(a)
        sa = stop(pa)  # (engaged and left waiting, it would fall back to real time after 0.5 s)
        flight_b = _fly(b)  # b was frozen meanwhile: its first period is its world's first
        sb = stop(pb)
    assert len(flight_a) == 365 and flight_a == flight_b
    assert sa["dds"]["grants"] == sb["dds"]["grants"] == 365
    assert sa["lockstep_fallbacks"] == sb["lockstep_fallbacks"] == 0
