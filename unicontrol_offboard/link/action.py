"""Arming and flight modes (MAVSDK's ``Action``): each command is confirmed from the vehicle's HEARTBEAT, not
from its COMMAND_ACK alone.

PX4 packs its flight mode into ``HEARTBEAT.custom_mode`` (:mod:`.px4`); MAV_CMD_DO_SET_MODE (176) takes
``param1 = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED``, ``param2`` the main mode and ``param3`` the sub mode.
MAV_CMD_COMPONENT_ARM_DISARM (400) takes ``param1`` 1/0 and, to force it, ``param2 = 21196``.
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from . import px4
from .errors import ConfirmationTimeout

FORCE_MAGIC = 21196  # MAV_CMD_COMPONENT_ARM_DISARM param2: force arming/disarming


class Action:
    """Arm, disarm, set a mode; no state of its own beyond its collaborators (the core and the commands)."""

    def __init__(self, core, commands):
        self._core = core
        self._commands = commands

    def arm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **command_options) -> None:
        """MAV_CMD_COMPONENT_ARM_DISARM (400) param1 = 1, confirmed by the HEARTBEAT's armed flag."""
        v = self._core.vehicle
        self._commands.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, FORCE_MAGIC if force else 0,
                               **command_options)
        self._confirm(lambda: v.armed, confirm_timeout_s, "arming")

    def disarm(self, *, force: bool = False, confirm_timeout_s: float = 3.0, **command_options) -> None:
        v = self._core.vehicle
        self._commands.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, FORCE_MAGIC if force else 0,
                               **command_options)
        self._confirm(lambda: not v.armed, confirm_timeout_s, "disarming")

    def set_mode(self, main: int, sub: int = 0, *, confirm_timeout_s: float = 3.0, **command_options) -> None:
        """MAV_CMD_DO_SET_MODE (176) with a PX4 main and sub mode; confirmed when the HEARTBEAT's
        ``custom_mode`` shows it."""
        self._commands.command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, main, sub,
                               **command_options)
        v = self._core.vehicle
        self._confirm(lambda: v.main_mode == main and (sub == 0 or v.sub_mode == sub), confirm_timeout_s,
                      f"mode {px4.mode_name(main, sub)}")

    def _confirm(self, predicate, timeout_s: float, what: str) -> None:
        core = self._core
        if not core.wait_for(predicate, timeout_s):
            raise ConfirmationTimeout(
                f"{core.url}: {what} was accepted, but after {timeout_s:g} s the HEARTBEAT still says "
                f"{core.vehicle}")
