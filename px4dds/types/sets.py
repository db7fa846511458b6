"""PX4 message sets: which topics a PX4 release bridges over uXRCE-DDS, with which struct and
MESSAGE_VERSION (the version gives the topic suffix ``_v<N>``, see px4dds.topics).

Verified against PX4/PX4-Autopilot and docs.px4.io (details in px4dds/README.md):
  "1.15"  tag v1.15.x: no message versioning; direct actuators via PR #22222.
  "1.16"  tag v1.16.0 (also used for v1.17.0, see README): VehicleStatus v1, the rest v0.
  "1.18"  release/1.18: VehicleStatus v4, ActuatorServos v1 (15), VehicleCommandAck v1.
  "1.14"  marker for v1.14: dds_topics.yaml bridges no actuator_motors / actuator_servos /
          thrust / torque topics (they came with PR #22222, merged for v1.15) and
          OffboardControlMode has a single ``actuator`` flag. Unsupported: exists so a test
          double can be built and refused.
"""
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

from px4dds.types import messages as m
from px4dds.types import vehicle_status as vs

IN, OUT = "in", "out"


@dataclass(frozen=True)
class TopicSpec:
    """One bridged topic: base name (e.g. 'vehicle_status'), direction seen from PX4, the uORB
    message, its MESSAGE_VERSION and the IDL struct. layout_verified=False marks structs that
    only stand in (the 1.14 marker) and must not be used to fly. optional=True: a vehicle may
    leave it out (detection does not require it; the link does without it)."""

    key: str
    direction: str
    message: str
    version: int
    idl: type
    layout_verified: bool = True
    optional: bool = False


@dataclass(frozen=True)
class MessageSet:
    """The topics of one PX4 release line."""

    name: str
    releases: tuple[str, ...]
    topics: Mapping[str, TopicSpec]
    supported: bool = True
    unsupported_reason: str = ""
    notes: tuple[str, ...] = field(default=())

    def spec(self, key: str) -> TopicSpec:
        """The TopicSpec of a base topic name; KeyError names the set and what it has."""
        try:
            return self.topics[key]
        except KeyError:
            raise KeyError(f"PX4 message set {self.name} has no topic {key!r} "
                           f"(it has: {', '.join(sorted(self.topics))})") from None

    def idl(self, key: str) -> type:
        """The IDL struct of a base topic name."""
        return self.spec(key).idl

    @property
    def direct_actuators(self) -> bool:
        """True if PX4 subscribes actuator_motors (offboard direct_actuator is possible)."""
        return "actuator_motors" in self.topics


def _set(name, releases, specs, **kw) -> MessageSet:
    topics = {s[0]: TopicSpec(*s) for s in specs}
    return MessageSet(name, releases, MappingProxyType(topics), **kw)


_IN_COMMON = [
    ("offboard_control_mode", IN, "OffboardControlMode", 0, m.OffboardControlMode),
    ("vehicle_command", IN, "VehicleCommand", 0, m.VehicleCommand),
    ("vehicle_thrust_setpoint", IN, "VehicleThrustSetpoint", 0, m.VehicleThrustSetpoint),
    ("vehicle_torque_setpoint", IN, "VehicleTorqueSetpoint", 0, m.VehicleTorqueSetpoint),
    ("actuator_motors", IN, "ActuatorMotors", 0, m.ActuatorMotors),
]
_OUT_COMMON = [
    ("vehicle_odometry", OUT, "VehicleOdometry", 0, m.VehicleOdometry),
    ("vehicle_control_mode", OUT, "VehicleControlMode", 0, m.VehicleControlMode),
    # the landed state: bridged by every release's dds_topics.yaml, optional so that a vehicle
    # without it is still detected (the link then treats "landed" as unknown)
    ("vehicle_land_detected", OUT, "VehicleLandDetected", 0, m.VehicleLandDetected, True, True),
]

V1_15 = _set("1.15", ("v1.15.0", "v1.15.1", "v1.15.2", "v1.15.3", "v1.15.4"), _IN_COMMON + _OUT_COMMON + [
    ("actuator_servos", IN, "ActuatorServos", 0, m.ActuatorServos8),
    ("vehicle_status", OUT, "VehicleStatus", 0, vs.VehicleStatusV0),
    ("vehicle_command_ack", OUT, "VehicleCommandAck", 0, m.VehicleCommandAck),
])

V1_16 = _set("1.16", ("v1.16.0", "v1.16.1", "v1.16.2", "v1.17.0"), _IN_COMMON + _OUT_COMMON + [
    ("actuator_servos", IN, "ActuatorServos", 0, m.ActuatorServos8),
    ("vehicle_status", OUT, "VehicleStatus", 1, vs.VehicleStatusV1),
    ("vehicle_command_ack", OUT, "VehicleCommandAck", 0, m.VehicleCommandAck),
], notes=("v1.17.0 is assumed equal to v1.16 for these topics; its VehicleStatus version was not "
          "verified against the tag. Version detection reports a v1.17 vehicle that differs.",))

V1_18 = _set("1.18", ("release/1.18",), _IN_COMMON + _OUT_COMMON + [
    ("actuator_servos", IN, "ActuatorServos", 1, m.ActuatorServos15),
    ("vehicle_status", OUT, "VehicleStatus", 4, vs.VehicleStatusV4),
    ("vehicle_command_ack", OUT, "VehicleCommandAck", 1, m.VehicleCommandAck),
], notes=("PX4 main after release/1.18 has moved on (VehicleStatus v5, VehicleCommand v1, "
          "VehicleCommandAck v2, VehicleOdometry v1); detection names such a vehicle.",))

V1_14 = _set("1.14", ("v1.14.0", "v1.14.1", "v1.14.2", "v1.14.3"), [
    ("offboard_control_mode", IN, "OffboardControlMode", 0, m.OffboardControlModeV114),
    ("vehicle_command", IN, "VehicleCommand", 0, m.VehicleCommand, False),
    ("vehicle_odometry", OUT, "VehicleOdometry", 0, m.VehicleOdometry, False),
    ("vehicle_control_mode", OUT, "VehicleControlMode", 0, m.VehicleControlMode, False),
    ("vehicle_status", OUT, "VehicleStatus", 0, vs.VehicleStatusV0, False),
], supported=False, unsupported_reason=(
    "PX4 v1.14 bridges no actuator_motors/actuator_servos (nor thrust/torque setpoints) over "
    "uXRCE-DDS; direct actuator offboard control needs PX4 v1.15 or later (PR #22222). "
    "Update the vehicle's firmware, or fly PX4 <= v1.13 over MAVLink."))

MESSAGE_SETS: Mapping[str, MessageSet] = MappingProxyType(
    {s.name: s for s in (V1_14, V1_15, V1_16, V1_18)})
SUPPORTED_SETS = tuple(s for s in MESSAGE_SETS.values() if s.supported)
