"""The vehicle link: what a flight needs from a vehicle, in terms that do not leak the wire protocol.

The runner flies through a :class:`VehicleLink` and nothing else. :class:`~.session.Session` implements it
over MAVLink (PX4 ≤ v1.13, our software Pixhawk); a DDS link (PX4 v1.15+ over uXRCE-DDS: ``VehicleOdometry``,
``VehicleStatus``, ``VehicleCommand``/``VehicleCommandAck``, ``OffboardControlMode``, ``ActuatorMotors`` /
``ActuatorServos``) implements it a second time. ``tests/link/conformance.py`` runs the same checks against
any implementation. Errors are the link's typed errors (:mod:`.errors`): ``VehicleTimeout``, ``StreamError``,
``CommandDenied(command, result)``, ``CommandTimeout``, ``ConfirmationTimeout``, all ``LinkError``.
PX4's ``VehicleCommand`` ids and ``VehicleCommandAck`` results are MAVLink's ``MAV_CMD``/``MAV_RESULT``
numbers, so both links raise the same errors with the same fields.

Obligations of an implementation (each one is what the MAVLink session does today):

1. **One thread, event-driven.** Every call is made from the flight's thread; every blocking call (connect,
   commands, confirmations, ``wait_state``) services the link while it waits: receives, updates the vehicle
   view, keeps the held setpoint stream and the link's own liveness messages going. ``keepalive()`` does
   the same from a helper thread while the caller blocks elsewhere (a confirmation prompt).
2. **connect** locks onto one autopilot and ignores every other source from then on; nothing within the
   timeout → ``VehicleTimeout`` naming where it listened (DDS: domain, namespace, the topics waited for).
3. **request_streams(rate_hz)** asks for the vehicle state at ``rate_hz``, checks it arrives (≥ 45 % of the
   rate, on the vehicle's clock) or raises ``StreamError``, and sets the control clock to that rate.
4. **States** (:class:`StateEvent`): ``state`` in :mod:`unicontrol_offboard.frames`' conventions (NED, body
   FRD, Hamilton scalar-first q of body relative to NED; convert at the boundary), ``time_us`` the vehicle's
   own timestamp, ``arrival_ns`` ``time.perf_counter_ns()`` when it arrived. ``wait_state`` returns the
   newest complete state (older ones are counted as superseded), never one it made up or repeated: no new
   state within the timeout → ``None`` (**state gap → stop**: the runner aborts). A state with NaN is handed
   on (and counted) so that the runner's NaN failsafe sees it. A sample repeated at the same vehicle time is
   not a new state for the held setpoint (a lockstep simulator would step twice).
5. **send_actuators(controls)**: the allocated, normalised signals in the airframe's output order (PX4's
   output functions): motors 0…1, servos −1…1, at most ``max_controls``. **NaN is never sent**: a non-finite
   value is replaced by that channel's safe value (motor idle, servo neutral) and counted; out of range is
   clipped and counted. Only outputs the airframe does not use may carry the wire format's "output off"
   (DDS: NaN in the unused ``ActuatorMotors``/``ActuatorServos`` slots); a link that splits motors from
   servos (DDS) takes the airframe's output list when it is made and never publishes a motor below 0 (PX4
   stops a non-reversible motor there). Returns ``time.perf_counter_ns()`` right after the send.
   Setpoints carry the control clock: first answered state's ``time_us`` + k · control period.
6. **The setpoint stream.** ``hold_setpoint(controls, rate_hz)`` re-sends ``controls`` whenever nothing was
   sent for ``1/rate_hz``, and answers each new state inside the link's own waits (a lockstep simulator keeps
   stepping during commands); ``None`` stops it. DDS: ``OffboardControlMode`` (``direct_actuator`` only) goes
   out with every setpoint, and at ≥ 2 Hz while one is held.
7. **start_offboard(controls)** streams first, then switches: at least ``prestream_s`` of wall or vehicle time
   (``wall_clock=False``: vehicle time only, so a lockstep flight does not depend on the machine) — PX4 over
   DDS: **> 1 s** (PX4 user guide, ``OffboardControlMode`` ≥ 2 Hz); MAVLink PX4 ≤ v1.13: a live stream —
   then asks for OFFBOARD and confirms it from the vehicle's own status (``ConfirmationTimeout`` otherwise).
   A refusal is ``CommandDenied`` with a ``hint`` of what to check on that autopilot. The setpoint stays held
   until ``hold_setpoint(None)``.
8. **The vehicle leaves OFFBOARD → stop commanding at once.** ``vehicle.offboard`` is the latest status
   received, updated before the next state is handed out; the runner stops sending when it turns False (or
   the vehicle disarms). The link sends setpoints (DDS: and ``OffboardControlMode``) only when the caller
   sends one or holds one, never on its own, so the stream stops when the runner stops (PX4 hands the
   vehicle back to OFFBOARD when a lost stream comes back); it never re-enters OFFBOARD by itself.
9. **close()** (also on exceptions and Ctrl-C, idempotent): if *we* entered OFFBOARD and the vehicle is still
   in it, leave for Hold (PX4 ``AUTO.LOITER``; refused, e.g. no global position → ``AUTO.LAND``); then
   **disarm when landed** (the vehicle says it is on the ground; ``close(disarm=True)`` forces it; in the
   air it stays armed in Hold); stop every stream; release the transport. Errors on the way are kept in
   ``close_errors``, never raised, except a ``KeyboardInterrupt``, re-raised after everything is closed.
10. **Vehicle texts** the vehicle sends (PX4 explains refusals and failsafes in them): ``vehicle_texts``,
    newest last, bounded; ``on_statustext`` called with each as it arrives. A link whose vehicle sends none
    leaves it empty.
11. **Counters** (``stats``): monotonic integers with at least the names of :class:`LinkCounters`.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from typing import Callable, Protocol, Sequence, runtime_checkable

from ..control.types import State

# RFC 5424 severities: MAVLink's MAV_SEVERITY and PX4's log levels use the same numbers (0 = emergency)
SEVERITY_NAMES = ("EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG")


@dataclass(frozen=True, slots=True)
class StateEvent:
    """A completed state, when it arrived (``time.perf_counter_ns``) and its vehicle time (µs)."""

    state: State
    arrival_ns: int
    time_us: int  # the vehicle's own timestamp of the state (its clock, not ours)
    source: str = ""  # which message completed it ("ODOMETRY", "VehicleOdometry", …): for logs only
    seq: int = 0  # 1, 2, … in arrival order


@dataclass(frozen=True, slots=True)
class VehicleText:
    """A text from the vehicle: when it arrived (``time.monotonic``), its severity (0 emergency … 7 debug)."""

    time_s: float
    severity: int
    text: str

    @property
    def severity_name(self) -> str:
        return SEVERITY_NAMES[self.severity] if 0 <= self.severity < len(SEVERITY_NAMES) else str(self.severity)


class VehicleView(Protocol):
    """What the link knows about the vehicle, from the latest status it received."""

    @property
    def armed(self) -> bool: ...

    @property
    def offboard(self) -> bool: ...  # flying in OFFBOARD (PX4 nav_state / main mode OFFBOARD)

    @property
    def mode(self) -> str: ...  # PX4's name: "POSCTL", "OFFBOARD", "AUTO.LOITER", "AUTO.LAND", …

    @property
    def on_ground(self) -> bool: ...  # the vehicle says it has landed

    @property
    def landed_state_known(self) -> bool: ...  # the vehicle reports its landed state at all


class LinkCounters(Protocol):
    """The counters every link keeps (more are welcome); ``as_dict()`` for the report."""

    states: int
    states_superseded: int
    states_nonfinite: int
    actuator_msgs: int
    controls_nonfinite: int
    controls_clipped: int
    commands: int
    command_retries: int

    def as_dict(self) -> dict: ...


@runtime_checkable
class VehicleLink(Protocol):
    """A link to one vehicle: the life cycle connect → request_streams → hold_setpoint → arm → start_offboard →
    (wait_state → send_actuators)* → close. The module docstring lists what an implementation must keep."""

    url: str  # where it connects, as the user wrote it
    opened_s: float  # time.monotonic() when it was opened (vehicle texts are timed from it)
    prestream_s: float  # how long start_offboard streams before it asks for OFFBOARD
    max_controls: int  # how many signals send_actuators takes
    on_statustext: Callable[[VehicleText], None] | None
    close_errors: list

    @property
    def vehicle(self) -> VehicleView: ...

    @property
    def vehicle_texts(self) -> Sequence[VehicleText]: ...

    @property
    def stats(self) -> LinkCounters: ...

    @property
    def closed(self) -> bool: ...

    def connect(self, timeout_s: float = 10.0) -> VehicleView: ...

    def request_streams(self, rate_hz: float = 200.0) -> dict: ...

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None: ...

    def arm(self) -> None: ...

    def disarm(self) -> None: ...

    def start_offboard(self, controls: Sequence[float], *, rate_hz: float = 20.0, wall_clock: bool = True) -> None: ...

    def leave_offboard(self) -> None: ...

    def wait_state(self, timeout_s: float) -> StateEvent | None: ...

    def send_actuators(self, controls: Sequence[float]) -> int: ...

    def pump(self, timeout_s: float = 0.0) -> None: ...

    def keepalive(self) -> contextlib.AbstractContextManager: ...

    def close(self, *, disarm: bool | None = None) -> None: ...

    def __enter__(self) -> "VehicleLink": ...

    def __exit__(self, *exc) -> None: ...
