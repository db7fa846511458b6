"""The QoS PX4's uXRCE-DDS client uses, and the matching QoS for the other side.

From src/modules/uxrce_dds_client/utilities.hpp (v1.15 … main):
  PX4 writers (fmu/out): reliability BEST_EFFORT, durability TRANSIENT_LOCAL, history KEEP_LAST
    (depth 0 given to the agent).
  PX4 readers (fmu/in): reliability BEST_EFFORT, durability VOLATILE, history KEEP_LAST with
    depth = 2 x the uORB queue length of the topic.
All of them carry the data representation XCDR1 (plain CDR) here: PX4 serializes plain CDR, and
Cyclone would otherwise offer XCDR2 for some types. A reader of PX4's topics must be best-effort
(a reliable reader does not match a best-effort writer).
"""
from cyclonedds.core import Policy, Qos

XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)


def px4_out_writer_qos() -> Qos:
    """What PX4 (or a software Pixhawk standing in for it) writes fmu/out topics with."""
    return Qos(Policy.Reliability.BestEffort, Policy.Durability.TransientLocal,
               Policy.History.KeepLast(1), XCDR1)


def px4_in_reader_qos(depth: int = 1) -> Qos:
    """What PX4 (or a software Pixhawk) reads fmu/in topics with."""
    if depth < 1:
        raise ValueError(f"reader history depth {depth}: need >= 1")
    return Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
               Policy.History.KeepLast(depth), XCDR1)


def offboard_out_reader_qos(depth: int = 1) -> Qos:
    """What an offboard process reads PX4's fmu/out topics with: best-effort, transient-local
    (gets the writer's last sample on joining, as PX4's ROS 2 examples do), keep-last."""
    if depth < 1:
        raise ValueError(f"reader history depth {depth}: need >= 1")
    return Qos(Policy.Reliability.BestEffort, Policy.Durability.TransientLocal,
               Policy.History.KeepLast(depth), XCDR1)


def offboard_in_writer_qos() -> Qos:
    """What an offboard process writes PX4's fmu/in topics with (matches PX4's volatile reader)."""
    return Qos(Policy.Reliability.BestEffort, Policy.Durability.Volatile,
               Policy.History.KeepLast(1), XCDR1)
