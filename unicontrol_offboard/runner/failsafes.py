"""The flight loop's failsafes (issue #4 §2), each a small check of one thing the loop sees: the reason the flight
must stop, or None. The loop stops commanding and aborts on the first reason; for a non-finite value it sends the
step's safe output first (runner/step.py ``NonFinite``).

* no new state within the mission's ``state_timeout_s`` (default 100 ms): :func:`state_gap`;
* the vehicle left OFFBOARD or disarmed (a pilot took over, a failsafe of its own flies it): :func:`left_offboard`
  — streaming on would fight the pilot, and would hand a PX4 back to OFFBOARD as soon as its failsafe clears;
* a NaN or inf in the state or computed from it: :func:`non_finite`;
* the flight ran longer than it may: :func:`over_time`.
"""

from __future__ import annotations


def in_offboard(vehicle) -> bool:
    """Whether the vehicle (the link's vehicle view, link/interface.py) reports that it flies in OFFBOARD."""
    return vehicle.offboard


def state_gap(event, timeout_s: float) -> str | None:
    """``event``: what the link's ``wait_state(timeout_s)`` returned (None: no new state in time)."""
    if event is not None:
        return None
    return f"state stream gap: no new state for {timeout_s * 1000:.0f} ms"


def left_offboard(vehicle) -> str | None:
    """The vehicle is no longer in OFFBOARD, or no longer armed."""
    if vehicle.armed and in_offboard(vehicle):
        return None
    return f"the vehicle left OFFBOARD: now {vehicle.mode}" + ("" if vehicle.armed else ", disarmed")


def non_finite(reason: str) -> str:
    """The abort reason for a non-finite value (``reason``: where the step found it)."""
    return f"non-finite value: {reason}"


def over_time(t_s: float, max_s: float) -> str | None:
    """Flight time ``t_s`` is past the longest flight allowed."""
    return f"mission exceeded {max_s:.0f} s of flight" if t_s > max_s else None
