"""DdsLink: the :class:`~..interface.VehicleLink` to PX4 v1.15+ over uXRCE-DDS (no ROS), on Cyclone DDS.

==================  ====================  ==============================================================
part (attribute)    module                owns
==================  ====================  ==============================================================
``core``            :mod:`.core`          participant, PX4's topics, WaitSet, vehicle lock, timers
``telemetry``       :mod:`.telemetry`     states (VehicleOdometry), the vehicle view, the stream check
``commands``        :mod:`.commands`      VehicleCommand → VehicleCommandAck, arm/disarm/modes
``setpoints``       :mod:`.setpoints`     OffboardControlMode + ActuatorMotors/Servos (or thrust/torque),
                                          the control clock, the held setpoint
==================  ====================  ==============================================================

Procedures as the MAVLink session's (:mod:`..offboard`): ``start_offboard`` streams **> 1 s** first (PX4
user guide: OffboardControlMode ≥ 2 Hz for > 1 s before switching; ``prestream_s = 1.1``), wall or vehicle
time (``wall_clock=False``: vehicle time only), then DO_SET_MODE OFFBOARD confirmed by ``nav_state``;
``close`` leaves OFFBOARD for AUTO.LOITER (refused → AUTO.LAND) if we entered it, disarms when
VehicleLandDetected says landed (or ``close(disarm=True)``), then deletes the participant. ``connect``
detects the vehicle's message set (px4dds.discovery) and refuses v1.14 or a set other than the URL's
before anything is armed.
"""

from __future__ import annotations

import contextlib
import time
from typing import Callable, Sequence

from px4dds.discovery import (MessageSetMismatchError, NoVehicleError, UnsupportedVehicleError,
                              wait_for_vehicle)

from .. import px4
from ..errors import CommandDenied, ConfirmationTimeout
from ..interface import StateEvent, VehicleText
from .commands import DdsCommands
from .core import DdsCore
from .errors import DdsVehicleTimeout, MessageSetMismatch, UnsupportedVehicle
from .setpoints import SetpointOutput
from .telemetry import DdsTelemetry
from .url import DdsUrl, parse_dds_url

PRESTREAM_S = 1.1  # > 1 s of OffboardControlMode before switching (PX4 user guide, offboard mode)


class DdsLink:
    """One PX4 vehicle on a DDS domain/namespace (module docstring)."""

    prestream_s = PRESTREAM_S

    def __init__(self, url: str | DdsUrl, airframe, *, output: str = "actuators",
                 control_rate_hz: float | None = None, safe_controls: Sequence[float] | None = None,
                 latest_only: bool = True, land_detector_thrust: bool = True):
        self.dds_url = parse_dds_url(url) if isinstance(url, str) else url
        self.url = self.dds_url.text
        if not self.dds_url.message_set.supported:
            raise UnsupportedVehicle(f"{self.url}: {self.dds_url.message_set.unsupported_reason}")
        self.opened_s = time.monotonic()
        self.core = DdsCore(self.dds_url)
        try:
            self.telemetry = DdsTelemetry(self.core, latest_only=latest_only)
            self.commands = DdsCommands(self.core, self.telemetry)
            self.setpoints = SetpointOutput(self.core, self.telemetry, airframe, output=output,
                                            control_rate_hz=control_rate_hz, safe_controls=safe_controls,
                                            land_detector_thrust=land_detector_thrust)
        except BaseException:
            self.core.close()
            raise
        self.core.add_wait_hook(self._answer_new_state)
        self.max_controls = self.setpoints.max_controls
        self.on_statustext: Callable[[VehicleText], None] | None = None  # PX4 sends no texts over DDS
        self.close_errors: list[BaseException] = []
        self.detection = None
        self.entered_offboard = False
        self._closed = False

    def _answer_new_state(self) -> None:
        ev = self.telemetry.take_pending()
        if ev is not None:
            self.setpoints.answer_in_wait(ev)

    # ------------------------------------------------------------------ what the link knows

    @property
    def vehicle(self):
        return self.core.vehicle

    @property
    def stats(self):
        return self.core.stats

    @property
    def vehicle_texts(self) -> tuple:
        return ()  # PX4's log messages are not bridged by default (dds_topics.yaml)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def latest(self) -> StateEvent | None:
        return self.telemetry.latest

    @property
    def output(self) -> str:
        return self.setpoints.output

    # ------------------------------------------------------------------ connecting

    def connect(self, timeout_s: float = 10.0):
        """Find the vehicle (px4dds.discovery: its endpoints and message set), then its first VehicleStatus."""
        u = self.dds_url
        t0 = time.monotonic()
        try:
            self.detection = wait_for_vehicle(self.core.participant, u.message_set, u.namespace, timeout_s)
        except NoVehicleError as exc:
            raise DdsVehicleTimeout(self.url, timeout_s, str(exc)) from None
        except UnsupportedVehicleError as exc:
            raise UnsupportedVehicle(f"{self.url}: {exc}") from None
        except MessageSetMismatchError as exc:
            raise MessageSetMismatch(f"{self.url}: {exc}") from None
        remaining = max(0.5, timeout_s - (time.monotonic() - t0))
        if not self.core.wait_for(lambda: self.vehicle.locked, remaining):
            raise DdsVehicleTimeout(self.url, timeout_s, f"the vehicle's topics are on {u.where}, but no "
                                    "VehicleStatus arrived (is the agent relaying PX4's fmu/out topics?)")
        return self.vehicle

    def request_streams(self, rate_hz: float = 200.0, **options) -> dict:
        report = self.telemetry.request_streams(rate_hz, **options)
        self.setpoints.default_control_rate(rate_hz)
        return report

    # ------------------------------------------------------------------ states and setpoints

    def wait_state(self, timeout_s: float) -> StateEvent | None:
        ev = self.telemetry.wait_state(timeout_s)
        if ev is not None:
            self.setpoints.state_handed_out()
        return ev

    def poll_state(self) -> StateEvent | None:
        return self.wait_state(0.0)

    def send_actuators(self, controls: Sequence[float]) -> int:
        self._require_vehicle()
        return self.setpoints.send(controls)

    def hold_setpoint(self, controls: Sequence[float] | None, rate_hz: float = 20.0) -> None:
        self.setpoints.hold_setpoint(controls, rate_hz)

    def pump(self, timeout_s: float = 0.0) -> None:
        self.core.pump(timeout_s)

    @contextlib.contextmanager
    def keepalive(self, period_s: float = 0.02):
        with self.core.keepalive(period_s):
            yield self

    def _require_vehicle(self) -> None:
        if not self.vehicle.locked:
            from ..errors import LinkError
            raise LinkError(f"{self.url}: not connected to a vehicle yet (call connect())")

    # ------------------------------------------------------------------ arming and modes

    def arm(self, **options) -> None:
        self.commands.arm(**options)

    def disarm(self, **options) -> None:
        self.commands.disarm(**options)

    def set_mode(self, main: int, sub: int = 0, **options) -> None:
        self.commands.set_mode(main, sub, **options)

    def start_offboard(self, controls: Sequence[float], *, prestream_s: float = PRESTREAM_S, rate_hz: float = 20.0,
                       wall_clock: bool = True, **mode_options) -> None:
        """Stream ``controls`` for ``prestream_s`` of wall or vehicle time (whichever passes first; vehicle time
        only with ``wall_clock=False``), then DO_SET_MODE OFFBOARD, confirmed by VehicleStatus."""
        self._require_vehicle()
        st, tel = self.stats, self.telemetry
        self.setpoints.hold_setpoint(controls, rate_hz)
        n0, wall0 = st.actuator_msgs, time.monotonic()
        veh0 = tel.latest.time_us if tel.latest is not None else None
        self.setpoints.send_held()

        def streamed() -> bool:
            if st.actuator_msgs - n0 < 2:
                return False
            if wall_clock and time.monotonic() - wall0 >= prestream_s:
                return True
            return veh0 is not None and tel.latest.time_us - veh0 >= prestream_s * 1e6

        self.core.wait_for(streamed, 2.0 * max(prestream_s, 2.0 / rate_hz) + 1.0)
        self.entered_offboard = True
        self.commands.set_mode(px4.MAIN_OFFBOARD, 0, **mode_options)

    def leave_offboard(self, main: int = px4.MAIN_AUTO, sub: int = px4.SUB_AUTO_LOITER, **mode_options) -> None:
        """OFFBOARD → AUTO.LOITER (Hold); refused → AUTO.LAND. Stops the held setpoint."""
        try:
            if self.vehicle.offboard:
                try:
                    self.commands.set_mode(main, sub, **mode_options)
                except (CommandDenied, ConfirmationTimeout):
                    if (main, sub) != (px4.MAIN_AUTO, px4.SUB_AUTO_LOITER):
                        raise
                    self.commands.set_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LAND, **mode_options)
        finally:
            self.entered_offboard = False
            self.setpoints.hold_setpoint(None)

    # ------------------------------------------------------------------ closing

    def _close_steps(self, disarm: bool | None, leave: bool):
        def leave_step():
            if leave and self.entered_offboard and self.vehicle.locked:
                self.leave_offboard()

        def disarm_step():
            v = self.vehicle
            if v.locked and v.armed and (disarm or (disarm is None and v.on_ground)):
                self.commands.disarm()

        return leave_step, disarm_step

    def close(self, *, disarm: bool | None = None, leave_offboard: bool = True) -> None:
        """Leave OFFBOARD (if we entered it), disarm if landed (or ``disarm=True``), delete the participant.
        Errors are kept in ``close_errors``; a KeyboardInterrupt is re-raised after everything is closed."""
        if self._closed:
            return
        interrupt = None
        try:
            for step in self._close_steps(disarm, leave_offboard):
                try:
                    step()
                except KeyboardInterrupt as exc:
                    interrupt = exc
                    self.close_errors.append(exc)
                except Exception as exc:  # noqa: BLE001 - close is best effort, errors are reported
                    self.close_errors.append(exc)
        finally:
            self._closed = True
            self.setpoints.hold_setpoint(None)
            self.core.close()
        if interrupt is not None:
            raise interrupt

    def __enter__(self) -> "DdsLink":
        return self

    def __exit__(self, *exc) -> None:
        self.close()
