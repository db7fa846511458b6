"""The DDS link's errors: the link's own (:mod:`..errors`), so the runner catches one family for both links.

px4dds.discovery's NoVehicleError / UnsupportedVehicleError / MessageSetMismatchError are turned into
these, keeping their messages (domain, namespace, the topics waited for, the usual causes; the version
and what to do; what differs).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from ..errors import LinkError, VehicleTimeout


class DdsVehicleTimeout(VehicleTimeout):
    """Nothing PX4-like on the domain (or no VehicleStatus) within the timeout."""

    def __init__(self, url: str, timeout_s: float, message: str):
        self.url, self.timeout_s = url, timeout_s
        LinkError.__init__(self, f"{url}: {message}")


class UnsupportedVehicle(LinkError):
    """The vehicle's topics say PX4 v1.14 (or older): no direct actuators over DDS. Refused before arming."""


class MessageSetMismatch(LinkError):
    """The vehicle speaks another PX4 message set than the URL's ``px4=`` (or none this program knows)."""


@dataclass
class DdsCounters:
    """The link's counters (interface obligation 11: at least :class:`~..interface.LinkCounters`)."""

    states: int = 0
    states_superseded: int = 0
    states_nonfinite: int = 0
    states_repeated: int = 0  # a sample at the same vehicle time as the previous one
    odometry_frame_unsupported: int = 0
    actuator_msgs: int = 0
    offboard_mode_msgs: int = 0
    thrust_msgs: int = 0
    torque_msgs: int = 0
    controls_nonfinite: int = 0
    controls_clipped: int = 0
    commands: int = 0
    command_retries: int = 0
    acks_in: int = 0
    acks_stale: int = 0  # acks that were there before we sent anything (PX4's transient-local history)
    statuses_in: int = 0
    land_detected_in: int = 0
    control_modes_in: int = 0
    foreign_samples: int = 0  # from a second writer on the vehicle's topics (another vehicle, same namespace)
    invalid_samples: int = 0  # DDS instance-state notices (a writer left), no data

    def as_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}
