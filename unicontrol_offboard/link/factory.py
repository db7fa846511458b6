"""``open_vehicle_link(url, …)``: the one place a flight's vehicle link is made from a URL.

``dds://…`` → :class:`~.dds.DdsLink` (PX4 v1.15+ over uXRCE-DDS; needs the airframe: its outputs are split
into ActuatorMotors / ActuatorServos), anything else → the MAVLink :class:`~.session.Session`
(``udp://``, ``serial:``, ``tcp:``, ``tlog:``, … see :mod:`.url`). What comes back is a VehicleLink either
way; the runner, missions, logs and reports do not see which.
"""

from __future__ import annotations

from typing import Sequence

from .actuators import N_CONTROLS


def is_dds(url: str | None) -> bool:
    from .dds.url import is_dds_url

    return is_dds_url(url)


def max_outputs(url: str | None) -> int | None:
    """How many outputs a link of this URL carries (None: DDS, checked per airframe by the link)."""
    return None if is_dds(url) else N_CONTROLS


def open_vehicle_link(url: str, *, airframe=None, tlog=None, control_rate_hz: float | None = None,
                      safe_controls: Sequence[float] | None = None, output: str = "actuators"):
    """A fresh, unconnected link to ``url``. ``tlog`` is MAVLink's (ignored over DDS); ``output`` is DDS's
    ("actuators": direct_actuator, "wrench": thrust_and_torque through PX4's allocator)."""
    if is_dds(url):
        from .dds import DdsLink

        if airframe is None:
            raise ValueError("a DDS link needs the airframe (its outputs go to ActuatorMotors/ActuatorServos)")
        safe = tuple(safe_controls)[:len(airframe.outputs)] if safe_controls is not None else None
        return DdsLink(url, airframe, output=output, control_rate_hz=control_rate_hz, safe_controls=safe)
    if output != "actuators":
        raise ValueError(f"--output {output}: only over DDS (PX4 v1.15+); MAVLink carries actuator controls")
    from .session import Session

    safe = None
    if safe_controls is not None:
        safe = tuple(safe_controls) + (0.0,) * (N_CONTROLS - len(safe_controls))
    return Session.open(url, tlog=tlog, control_rate_hz=control_rate_hz, safe_controls=safe)
