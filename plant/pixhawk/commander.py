"""The software Pixhawk's commander: arming, modes, the offboard-loss failsafe and auto-disarm, as PX4 v1.13's
commander has them — whatever protocol the commands and setpoints come in by.

Modes are PX4's, by name: ``MANUAL``, ``ALTCTL``, ``POSCTL``, ``STABILIZED`` (they need RC, which there is not:
the outputs are idle), ``OFFBOARD``, ``HOLD`` (AUTO.LOITER) and ``LAND`` (AUTO.LAND). The *selected* mode is what
the user asked for (PX4's main state); the *flown* mode (``mode``, PX4's nav state) is the selected one, or the
failsafe's.

Offboard rules: selecting OFFBOARD, or arming in it, is refused (TEMPORARILY_REJECTED) unless an offboard signal
(:meth:`Commander.offboard_signal`: a setpoint arrived) is younger than COM_OF_LOSS_T. In OFFBOARD and armed, a
gap longer than COM_OF_LOSS_T (simulation time, checked every :meth:`Commander.tick`) is an offboard loss: the
failsafe flies the action of COM_OBL_ACT (there is no RC) while OFFBOARD stays selected — 0 Land (default), 1
Hold, 2 Return (Hold here), 3 Terminate (outputs off, disarmed, cannot re-arm), 4 Lockdown (outputs off, still
armed), -1 Disabled (the last setpoint stays); which parameter says what is :func:`loss_action_v1_13`, given to
the commander as ``loss_action`` (PX4 v1.14+ reads COM_OBL_RC_ACT: :func:`loss_action_v1_16`). When the signal comes
back the vehicle flies OFFBOARD again (not after Terminate); selecting another mode ends it. Auto-disarm
(COM_DISARM_LAND, COM_DISARM_PRFLT), in every mode: landed for COM_DISARM_LAND s after having taken off, or not
taken off COM_DISARM_PRFLT s after arming.

The commander owns this state and nothing else. Its inputs are method calls with the simulation time; its
answers are :class:`Result` values (PX4's vehicle_command_ack results, equal to MAV_RESULT's) and events for the
listeners of :meth:`Commander.subscribe`, in the order they happen: :class:`Text` (what PX4 announces),
:class:`StatusChanged` (arming, flown mode or lockdown changed: announce the status now) and
:class:`OffboardLost` (a failsafe began). A MAVLink or a DDS face translates its protocol to these calls.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

from plant.pixhawk.params import OBL_DISABLED, OBL_HOLD, OBL_LOCKDOWN, OBL_RETURN, OBL_TERMINATE

MODES = ("MANUAL", "ALTCTL", "POSCTL", "OFFBOARD", "STABILIZED", "HOLD", "LAND")
NEEDS_RC = frozenset({"MANUAL", "ALTCTL", "POSCTL", "STABILIZED"})
NAV_MODES = frozenset({"HOLD", "LAND"})  # the modes the vehicle flies itself (plant.pixhawk.nav)


class Result(IntEnum):
    """A command's outcome (PX4 vehicle_command_ack; the same numbers as MAV_RESULT)."""

    ACCEPTED = 0
    TEMPORARILY_REJECTED = 1
    DENIED = 2
    UNSUPPORTED = 3
    FAILED = 4


@dataclass(frozen=True, slots=True)
class Text:
    """Something PX4's commander announces (STATUSTEXT over MAVLink)."""

    text: str
    severity: str = "info"  # info | warning | critical


@dataclass(frozen=True, slots=True)
class StatusChanged:
    """Arming, the flown mode or lockdown changed. ``nav_entry``: the vehicle starts flying Hold or Land afresh (the
    mode was entered, or the vehicle armed in it): their controllers start over from the current estimate."""

    nav_entry: bool = False


@dataclass(frozen=True, slots=True)
class OffboardLost:
    """The offboard-loss failsafe began after ``gap_s`` of simulation time without a signal; ``action``: what it
    does (:data:`LOSS_ACTIONS`)."""

    gap_s: float
    action: str


LOSS_ACTIONS = ("Land", "Hold", "Terminate", "Lockdown", "Disarm")  # what an offboard-loss failsafe can do here
_V1_13 = {OBL_DISABLED: None, OBL_HOLD: "Hold", OBL_RETURN: "Hold", OBL_TERMINATE: "Terminate",
          OBL_LOCKDOWN: "Lockdown"}


def loss_action_v1_13(params) -> str | None:
    """PX4 v1.13 without RC: COM_OBL_ACT -1 Disabled (None), 0 Land, 1 Hold, 2 Return (Hold: no return-to-launch
    is flown here; PX4's own fallback order Return -> Hold -> Land), 3 Terminate, 4 Lockdown."""
    return _V1_13.get(params.get_int("COM_OBL_ACT"), "Land")


_V1_16 = {4: "Land", 5: "Hold", 6: "Terminate", 7: "Disarm"}


def loss_action_v1_16(params) -> str:
    """PX4 v1.14 … v1.18 (commander_params.c COM_OBL_RC_ACT, default 0; failsafe.cpp fromOffboardLossActParam and
    checkModeFallback): 0 Position, 1 Altitude, 2 Stabilized — without RC none can run, and the mode fallback ends
    in Return —, 3 Return (Hold here, as for v1.13), 4 Land, 5 Hold, 6 Terminate, 7 Disarm. No delay
    (COM_FAIL_ACT_T applies to user-takeover-Auto actions only; the mode fallback allows takeover always)."""
    return _V1_16.get(params.get_int("COM_OBL_RC_ACT"), "Hold")


class Commander:
    """Arming, the selected and flown modes, the offboard-loss failsafe, termination and auto-disarm.

    ``params``: the parameter store (COM_OF_LOSS_T, COM_DISARM_LAND, COM_DISARM_PRFLT, read when needed);
    ``preflight_ok()``: whether arming is possible (an estimate exists); ``loss_action(params)``: the offboard-loss
    action now (one of :data:`LOSS_ACTIONS`, None: disabled); ``in_air``: an air start, armed in Hold and not
    landed; ``any_mode_disarmed``: PX4 v1.14+ (UserModeIntention::change) takes any mode while disarmed — OFFBOARD
    without a signal too, arming then refuses it — and none out of termination."""

    def __init__(self, params, *, preflight_ok, loss_action=loss_action_v1_13, in_air: bool = False,
                 any_mode_disarmed: bool = False):
        self._params, self._preflight_ok, self._loss_action = params, preflight_ok, loss_action
        self._any_mode_disarmed = any_mode_disarmed
        self._armed = in_air
        self._mode = "HOLD" if in_air else "MANUAL"
        self._offboard_selected = False
        self._failsafe = self._lockdown = self._terminated = False
        self._landed = not in_air
        self._taken_off = in_air  # since arming (PX4 _have_taken_off_since_arming)
        self._armed_at_us = 0
        self._landed_since_us: int | None = None
        self._signal_us: int | None = None  # the last offboard signal
        self._listeners: list = []

    # ------------------------------------------------------------ state
    @property
    def armed(self) -> bool:
        return self._armed

    @property
    def mode(self) -> str:
        """The flown mode (PX4's nav state)."""
        return self._mode

    @property
    def offboard_selected(self) -> bool:
        """OFFBOARD is the selected mode (PX4's main state); the flown mode may be a failsafe's."""
        return self._offboard_selected

    @property
    def failsafe(self) -> bool:
        """An offboard loss flies the failsafe's action while OFFBOARD stays selected."""
        return self._failsafe

    @property
    def lockdown(self) -> bool:
        """The Lockdown failsafe: outputs off, still armed."""
        return self._lockdown

    @property
    def terminated(self) -> bool:
        """Flight terminated: outputs off, disarmed, never armed again."""
        return self._terminated

    @property
    def outputs_off(self) -> bool:
        return not self._armed or self._terminated or self._lockdown

    def subscribe(self, listener) -> None:
        """``listener(event)`` for every :class:`Text`, :class:`StatusChanged` and :class:`OffboardLost`."""
        self._listeners.append(listener)

    def _emit(self, event) -> None:
        for listener in self._listeners:
            listener(event)

    # ----------------------------------------------------- offboard signal
    def offboard_signal(self, now_us: int) -> None:
        """An offboard setpoint arrived (PX4's offboard_control_mode): it keeps OFFBOARD alive."""
        self._signal_us = now_us

    def offboard_stream_ok(self, now_us: int) -> bool:
        return self._signal_us is not None and now_us - self._signal_us <= self._params["COM_OF_LOSS_T"] * 1e6

    # ------------------------------------------------------------ commands
    def arm(self, now_us: int) -> Result:
        if self._armed:
            return Result.ACCEPTED
        refusal = self._arming_refusal(now_us)
        if refusal is not None:
            self._emit(Text(*refusal))
            return Result.TEMPORARILY_REJECTED
        self._failsafe = self._lockdown = False
        self._arm(now_us, nav_entry=self._mode == "HOLD")
        return Result.ACCEPTED

    def _arming_refusal(self, now_us: int) -> tuple[str, str] | None:
        if self._terminated:
            return "Arming denied: flight terminated", "critical"
        if not self._preflight_ok():
            return "Arming denied: no estimate yet", "warning"
        if self._mode == "OFFBOARD" and not self.offboard_stream_ok(now_us):
            return "Arming denied: no offboard setpoints", "warning"
        if self._mode == "LAND":
            return "Arming denied: Land mode", "warning"
        return None

    def disarm(self, force: bool = False) -> Result:
        """Disarm; in the air only with ``force`` (PX4: param2 21196)."""
        if not self._armed:
            return Result.ACCEPTED
        if not self._landed and not force:
            self._emit(Text("Disarming denied: not landed", "warning"))
            return Result.TEMPORARILY_REJECTED
        self._disarm("command")
        return Result.ACCEPTED

    def select_mode(self, name: str, now_us: int) -> Result:
        """A mode the user selects: it replaces OFFBOARD and any failsafe over it."""
        if self._any_mode_disarmed and (self._terminated or not self._armed):
            return self._select_v1_14(name)
        if name == "OFFBOARD" and not self.offboard_stream_ok(now_us):
            self._emit(Text("Switching to Offboard is currently not available", "critical"))
            return Result.TEMPORARILY_REJECTED
        if name in NEEDS_RC and self._armed:
            self._emit(Text("Mode needs RC: not available in flight", "warning"))
            return Result.TEMPORARILY_REJECTED
        if name not in MODES:
            return Result.DENIED
        self._offboard_selected = name == "OFFBOARD"
        self._failsafe = self._lockdown = False
        self._fly(name)
        return Result.ACCEPTED

    def _select_v1_14(self, name: str) -> Result:
        if name not in MODES:
            return Result.DENIED
        if self._terminated:
            return Result.TEMPORARILY_REJECTED
        self._offboard_selected, self._failsafe, self._lockdown = name == "OFFBOARD", False, False
        self._fly(name)
        return Result.ACCEPTED

    def terminate(self) -> Result:
        """Flight termination: outputs off and disarmed, for good."""
        self._terminated = True
        self._emit(Text("Flight termination", "critical"))
        self._disarm("termination")
        return Result.ACCEPTED

    # ------------------------------------------------------ periodic checks
    def tick(self, now_us: int) -> None:
        """Every flight-stack tick: the offboard-loss failsafe, and its end when the signal is back."""
        if not (self._armed and self._offboard_selected and not self._terminated):
            return
        if not self._failsafe:
            gap = (now_us - self._signal_us) * 1e-6 if self._signal_us is not None else float("inf")
            if gap > self._params["COM_OF_LOSS_T"]:
                action = self._loss_action(self._params)
                if action is not None:
                    self._offboard_lost(gap, action)
        elif self.offboard_stream_ok(now_us):  # setpoints again: OFFBOARD is still the selected mode (PX4)
            self._failsafe = self._lockdown = False
            self._emit(Text("Failsafe mode deactivated"))
            self._fly("OFFBOARD")

    def land_detected(self, now_us: int, landed: bool) -> None:
        """The land detector's verdict (50 Hz), and PX4's auto-disarm on it (a value <= 0 disables either)."""
        self._landed = landed
        if not self._armed:
            self._landed_since_us = None
            return
        if not landed:
            self._taken_off, self._landed_since_us = True, None
            return
        if self._taken_off:
            delay = self._params["COM_DISARM_LAND"]
            if delay <= 0:
                return
            if self._landed_since_us is None:
                self._landed_since_us = now_us
            if now_us - self._landed_since_us >= delay * 1e6:
                self._emit(Text("Landing detected"))
                self._disarm("auto disarm on land")
            return
        delay = self._params["COM_DISARM_PRFLT"]
        if delay > 0 and now_us - self._armed_at_us >= delay * 1e6:
            self._emit(Text(f"No takeoff within {delay:g} s of arming"))
            self._disarm("auto preflight disarming")

    # ------------------------------------------------------------ internals
    def _offboard_lost(self, gap_s: float, action: str) -> None:
        self._emit(OffboardLost(gap_s, action))
        self._failsafe = True
        self._emit(Text(f"Failsafe: no offboard (gap {gap_s:.3f}s), {action}", "critical"))
        if action == "Terminate":
            self._terminated = True
            self._fly("HOLD")
            self._disarm("flight termination")
        elif action == "Lockdown":
            self._lockdown = True
            self._emit(StatusChanged())
        elif action == "Disarm":
            self._disarm("offboard loss")
        else:
            self._fly("HOLD" if action == "Hold" else "LAND")

    def _fly(self, name: str) -> None:
        """The flown mode (PX4's nav state)."""
        if name != self._mode:
            self._mode = name
            self._emit(StatusChanged(nav_entry=name in NAV_MODES))

    def _arm(self, now_us: int, nav_entry: bool) -> None:
        self._armed = True
        self._taken_off, self._armed_at_us, self._landed_since_us = False, now_us, None
        self._emit(Text("Armed by command"))
        self._emit(StatusChanged(nav_entry=nav_entry))

    def _disarm(self, reason: str) -> None:
        if not self._armed:
            return
        self._armed = False
        self._failsafe = self._lockdown = False
        self._emit(Text(f"Disarmed by {reason}"))
        self._emit(StatusChanged())
