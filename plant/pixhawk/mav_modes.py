"""The commander's state in MAVLink's words, as PX4 v1.13 sends them: HEARTBEAT ``base_mode`` and ``custom_mode``
(PX4 main mode << 16 | sub mode << 24), ``system_status``, and a PX4 custom mode back to a mode name."""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

M = mavlink
CUSTOM_MODES = {"MANUAL": (1, 0), "ALTCTL": (2, 0), "POSCTL": (3, 0), "OFFBOARD": (6, 0), "STABILIZED": (7, 0),
                "HOLD": (4, 3), "LAND": (4, 6)}
_CUSTOM_INT = {name: (main << 16) | (sub << 24) for name, (main, sub) in CUSTOM_MODES.items()}
_RC_MAIN = {1: "MANUAL", 2: "ALTCTL", 3: "POSCTL", 7: "STABILIZED"}
_AUTO = (M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | M.MAV_MODE_FLAG_AUTO_ENABLED | M.MAV_MODE_FLAG_GUIDED_ENABLED
         | M.MAV_MODE_FLAG_STABILIZE_ENABLED)
_MANUAL = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | M.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
_BASE = {name: _AUTO if name in ("OFFBOARD", "HOLD", "LAND") else _MANUAL for name in CUSTOM_MODES}


def base_mode(mode: str, armed: bool) -> int:
    return _BASE[mode] | (M.MAV_MODE_FLAG_SAFETY_ARMED if armed else 0)


def custom_mode(mode: str) -> int:
    return _CUSTOM_INT[mode]


def system_status(commander) -> int:
    if commander.terminated:
        return M.MAV_STATE_FLIGHT_TERMINATION
    if commander.failsafe:
        return M.MAV_STATE_CRITICAL
    return M.MAV_STATE_ACTIVE if commander.armed else M.MAV_STATE_STANDBY


def mode_from_custom(main: int, sub: int) -> str | None:
    """The mode a DO_SET_MODE / SET_MODE with this PX4 custom mode selects; None if not supported here."""
    if main == 6:
        return "OFFBOARD"
    if main == 4:
        return {3: "HOLD", 6: "LAND"}.get(sub)
    return _RC_MAIN.get(main)
