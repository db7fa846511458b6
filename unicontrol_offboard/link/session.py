"""The MAVLink session: one facade over parts that each own their state (MAVSDK's ``System`` + plugins).

==================  ======================  ==========================================================
part (attribute)    module                  owns
==================  ======================  ==========================================================
``core``            :mod:`.core`            transport, parser, tlog, counters, vehicle lock, HEARTBEAT
``texts``           :mod:`.texts`           the vehicle's STATUSTEXTs (reassembled)
``commands``        :mod:`.commands`        COMMAND_LONG → COMMAND_ACK, retries, refusals
``telemetry``       :mod:`.telemetry`       the state stream, asking for and measuring streams
``actuators``       :mod:`.actuators`       SET_ACTUATOR_CONTROL_TARGET, the control clock, the held setpoint
``action``          :mod:`.action`          arm, disarm, flight modes (confirmed from the HEARTBEAT)
``offboard``        :mod:`.offboard`        enter/leave OFFBOARD, the two steps of closing
==================  ======================  ==========================================================

:class:`Session` implements :class:`~.interface.VehicleLink` (the obligations are listed there). Single-threaded
and event-driven: every blocking call pumps the core, which reads the transport, dispatches messages to the
parts and runs the timers (our HEARTBEAT at 1 Hz; the held setpoint, re-sent when nothing was sent for one
period). For code that blocks elsewhere (a confirmation prompt), ``with session.keepalive():`` runs the
timers from a helper thread.

Typical use (the runner)::

    with Session.open("udp://:14540", tlog="flight.tlog") as link:
        link.connect(timeout_s=10)                  # HEARTBEAT, lock onto the autopilot
        link.request_streams(rate_hz=200)           # SET_MESSAGE_INTERVAL + rate check
        link.hold_setpoint(idle)                    # setpoint stream before offboard
        link.arm()
        link.start_offboard(idle)                   # DO_SET_MODE OFFBOARD, confirmed by HEARTBEAT
        link.hold_setpoint(None)                    # from now on the loop's own sends are the stream
        while flying:
            ev = link.wait_state(timeout_s=0.1)     # None: stream gap -> failsafe
            u = controller_and_allocation(ev.state)
            sent_ns = link.send_actuators(u)        # latency = sent_ns - ev.arrival_ns
    # close(): leave offboard (AUTO.LOITER), disarm if landed, close the tlog — also on exceptions/Ctrl-C
"""

from __future__ import annotations

import contextlib
import time
from typing import Callable, Sequence

from . import px4
from .action import Action
from .actuators import N_CONTROLS, ActuatorOutput
from .commands import Commands
from .core import DEFAULT_COMPONENT_ID, DEFAULT_SYSTEM_ID, MavlinkCore, open_url
from .interface import StateEvent, VehicleText
from .offboard import PRESTREAM_COUNT, PRESTREAM_S, Offboard
from .telemetry import Telemetry
from .texts import VehicleTexts

__all__ = ["DEFAULT_COMPONENT_ID", "DEFAULT_SYSTEM_ID", "Session", "StateEvent", "VehicleText"]


class Session:
    """MAVLink 2 session with one vehicle: the :class:`~.interface.VehicleLink` over MAVLink."""

    prestream_s = PRESTREAM_S
    max_controls = N_CONTROLS

    def __init__(self, transport, *, system_id: int = DEFAULT_SYSTEM_ID, component_id: int = DEFAULT_COMPONENT_ID,
                 tlog=None, target_system: int | None = None, state_source: str = "auto",
                 heartbeat_period_s: float = 1.0, latest_only: bool = True,
                 safe_controls: Sequence[float] | None = None, control_rate_hz: float | None = None):
        self.core = MavlinkCore(transport, system_id=system_id, component_id=component_id, tlog=tlog,
                                target_system=target_system, heartbeat_period_s=heartbeat_period_s)
        self.texts = VehicleTexts(self.core)
        self.commands = Commands(self.core, self.texts)
        self.telemetry = Telemetry(self.core, self.commands, state_source=state_source, latest_only=latest_only)
        self.actuators = ActuatorOutput(self.core, self.telemetry, safe_controls=safe_controls,
                                        control_rate_hz=control_rate_hz)
        self.action = Action(self.core, self.commands)
        self.offboard = Offboard(self.core, self.action, self.actuators, self.telemetry)
        self.core.add_wait_hook(self._answer_new_state)
        self.url = self.core.url
        self.opened_s = time.monotonic()
        self.close_errors: list[BaseException] = []
        self._closed = False

    @classmethod
    def open(cls, url, *, transport_options: dict | None = None, **kwargs) -> "Session":
        """Parse ``url``, open its transport and wrap it in a session (``kwargs`` go to ``__init__``)."""
        transport = open_url(url, transport_options)
        try:
            return cls(transport, **kwargs)
        except BaseException:
            transport.close()  # e.g. the tlog could not be created: do not leak the socket
            raise

    def _answer_new_state(self) -> None:
        """(wait hook) a state that arrived inside one of our waits is answered by the held setpoint."""
        ev = self.telemetry.take_pending()
        if ev is not None:
            self.actuators.answer_in_wait(ev)

    # ------------------------------------------------------------------ what the parts know

    @property
    def transport(self):
        return self.core.transport

    @property
    def stats(self):
        return self.core.stats

    @property
    def vehicle(self) -> px4.VehicleStatus:
        return self.core.vehicle

    @property
    def system_id(self) -> int:
        return self.core.system_id

    @property
    def component_id(self) -> int:
        return self.core.component_id

    @property
    def state_driver(self) -> str | None:
        return self.telemetry.state_driver

    @property
    def latest(self) -> StateEvent | None:
        return self.telemetry.latest

    @property
    def control_period_s(self) -> float | None:
        return self.actuators.control_period_s

    @property
    def vehicle_texts(self):
        return self.texts.entries

    @property
    def on_statustext(self) -> Callable[[VehicleText], None] | None:
        return self.texts.on_text

    @on_statustext.setter
    def on_statustext(self, callback: Callable[[VehicleText], None] | None) -> None:
        self.texts.on_text = callback

    def vehicle_texts_since(self, t_monotonic: float) -> tuple[str, ...]:
        return self.texts.since(t_monotonic)

    @property
    def closed(self) -> bool:
        return self._closed

    # ------------------------------------------------------------------ receiving

    def pump(self, timeout_s: float = 0.0) -> None:
        self.core.pump(timeout_s)

    @contextlib.contextmanager
    def keepalive(self, period_s: float = 0.02):
        """Run the timers (HEARTBEAT, held setpoint) from a helper thread while the caller blocks elsewhere."""
        with self.core.keepalive(period_s):
            yield self

    def connect(self, timeout_s: float = 10.0) -> px4.VehicleStatus:
        return self.core.connect(timeout_s)

    def wait_heartbeat(self, timeout_s: float = 3.0) -> bool:
        return self.core.wait_heartbeat(timeout_s)

    def pump_for(self, duration_s: float) -> None:
        """Keep the link alive (timers, held setpoint) for ``duration_s``."""
        end = time.monotonic() + duration_s
        self.core.wait_for(lambda: time.monotonic() >= end, duration_s)

    def wait_state(self, timeout_s: float) -> StateEvent | None:
        """The newest new state, or None after ``timeout_s`` (:meth:`.telemetry.Telemetry.wait_state`)."""
        ev = self.telemetry.wait_state(timeout_s)
        if ev is not None:
            self.actuators.state_handed_out()
        return ev

    def poll_state(self) -> StateEvent | None:
        """Non-blocking :meth:`wait_state`."""
        return self.wait_state(0.0)

    def request_streams(self, rate_hz: float = 200.0, **options) -> dict:
        """Ask for and check the state streams (:meth:`.telemetry.Telemetry.request_streams`), and run the
        control clock at ``rate_hz`` unless the session was given one."""
        report = self.telemetry.request_streams(rate_hz, **options)
        self.actuators.default_control_rate(rate_hz)
        return report

    def set_message_interval(self, msg_id: int, rate_hz: float, **command_options) -> None:
        self.telemetry.set_message_interval(msg_id, rate_hz, **command_options)

    def measure_streams(self, msg_ids, window_s: float) -> dict:
        return self.telemetry.measure_streams(msg_ids, window_s)

    # ------------------------------------------------------------------ sending

    def send_message(self, msg) -> None:
        self.core.send_message(msg)

    def send_heartbeat(self) -> None:
        self.core.send_heartbeat()

    def command(self, command: int, *params: float, **options):
        return self.commands.command(command, *params, **options)

    def send_actuators(self, controls: Sequence[float], time_usec: int | None = None, group: int = 0) -> int:
        return self.actuators.send_actuators(controls, time_usec, group)

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None:
        self.actuators.hold_setpoint(controls, rate_hz)

    def stream_setpoints(self, controls: Sequence[float], duration_s: float, rate_hz: float = 20.0) -> None:
        """Hold ``controls`` and pump for ``duration_s`` (the hold stays on afterwards)."""
        self.actuators.hold_setpoint(controls, rate_hz)
        self.actuators.send_held()
        self.core.wait_for(lambda: False, duration_s)

    # ------------------------------------------------------------------ arming and modes

    def arm(self, **options) -> None:
        self.action.arm(**options)

    def disarm(self, **options) -> None:
        self.action.disarm(**options)

    def set_mode(self, main: int, sub: int = 0, **options) -> None:
        self.action.set_mode(main, sub, **options)

    def start_offboard(self, controls: Sequence[float], *, prestream_s: float = PRESTREAM_S,
                       prestream_count: int = PRESTREAM_COUNT, rate_hz: float = 20.0, wall_clock: bool = True,
                       **mode_options) -> None:
        self.offboard.start(controls, prestream_s=prestream_s, prestream_count=prestream_count, rate_hz=rate_hz,
                            wall_clock=wall_clock, **mode_options)

    def leave_offboard(self, main: int = px4.MAIN_AUTO, sub: int = px4.SUB_AUTO_LOITER, **mode_options) -> None:
        self.offboard.leave(main, sub, **mode_options)

    # ------------------------------------------------------------------ closing

    def close(self, *, disarm: bool | None = None, leave_offboard: bool = True) -> None:
        """Leave offboard (if we entered it), disarm (``True``; ``None``: only if EXTENDED_SYS_STATE says the
        vehicle is on the ground), then flush and close the tlog and the transport. Errors on the way are kept
        in ``close_errors``, never raised — except a KeyboardInterrupt, re-raised after everything is closed."""
        if self._closed:
            return
        interrupt: BaseException | None = None
        try:
            for step in (lambda: self.offboard.close_mode(leave_offboard), lambda: self.offboard.close_disarm(disarm)):
                try:
                    step()
                except KeyboardInterrupt as exc:
                    interrupt = exc
                    self.close_errors.append(exc)
                except Exception as exc:  # noqa: BLE001 - close is best effort, errors are reported
                    self.close_errors.append(exc)
        finally:
            self._closed = True
            self.actuators.hold_setpoint(None)
            self.core.close()
        if interrupt is not None:
            raise interrupt

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
