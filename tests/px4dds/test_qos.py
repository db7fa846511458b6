"""QoS: PX4's writer/reader QoS match the offboard side's, a reliable reader does not match PX4's
best-effort writers, and the XCDR1 data representation is what is offered (an XCDR2-only
reader does not match). Real Cyclone participants on loopback, in this process."""
import time

from cyclonedds.core import Policy, Qos
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from px4dds import qos
from px4dds.config import open_participant, pick_free_domain
from px4dds.types.messages import ActuatorMotors, VehicleOdometry


def _matched(writer, reader, timeout_s=2.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if writer.get_matched_subscriptions() and reader.get_matched_publications():
            return True
        time.sleep(0.02)
    return False


def _pair(writer_qos, reader_qos, idl=VehicleOdometry, name="rt/fmu/out/vehicle_odometry"):
    domain_id = pick_free_domain(start=60)
    a, b = open_participant(domain_id), open_participant(domain_id)
    writer = DataWriter(a, Topic(a, name, idl), qos=writer_qos)
    reader = DataReader(b, Topic(b, name, idl), qos=reader_qos)
    return writer, reader


def test_px4_out_matches_offboard_reader():
    writer, reader = _pair(qos.px4_out_writer_qos(), qos.offboard_out_reader_qos())
    assert _matched(writer, reader)


def test_offboard_writer_matches_px4_in_reader():
    writer, reader = _pair(qos.offboard_in_writer_qos(), qos.px4_in_reader_qos(8),
                           ActuatorMotors, "rt/fmu/in/actuator_motors")
    assert _matched(writer, reader)


def test_reliable_reader_does_not_match_px4_writer():
    reliable = Qos(Policy.Reliability.Reliable(0), Policy.Durability.Volatile, qos.XCDR1)
    writer, reader = _pair(qos.px4_out_writer_qos(), reliable)
    assert not _matched(writer, reader, timeout_s=1.0)


def test_xcdr1_is_the_offered_representation():
    xcdr2_only = Qos(Policy.Reliability.BestEffort,
                     Policy.DataRepresentation(use_xcdrv2_representation=True))
    writer, reader = _pair(qos.px4_out_writer_qos(), xcdr2_only)
    assert not _matched(writer, reader, timeout_s=1.0)
