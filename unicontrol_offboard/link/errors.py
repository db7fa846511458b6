"""Typed errors of the MAVLink link (in the manner of MAVSDK's ``OffboardError(result)``).

A user of the link catches these, never a bare integer or a socket error:

* :class:`LinkUrlError` — a connection URL that cannot be parsed (the message says why and shows the forms).
* :class:`TransportError` — the transport could not be opened or broke (port in use, device missing, peer closed).
* :class:`VehicleTimeout` — no HEARTBEAT from an autopilot within the timeout; names the URL.
* :class:`CommandDenied` — a COMMAND_ACK with a result other than ACCEPTED (``.result``, ``.result_name``).
* :class:`CommandTimeout` — no COMMAND_ACK after all retransmissions.
* :class:`ConfirmationTimeout` — the command was accepted but the vehicle's HEARTBEAT never showed the
  requested state (mode or armed flag).
* :class:`StreamError` — a requested state stream is missing or far below the requested rate.

``LinkError`` (the base), ``LinkUrlError`` and ``TransportError`` are :mod:`mavio.errors`', re-exported here;
the others derive from ``LinkError`` too, so ``except LinkError`` catches everything the link raises.
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from mavio.errors import LinkError, LinkUrlError, TransportError

__all__ = ["LinkError", "LinkUrlError", "TransportError", "VehicleTimeout", "CommandDenied", "CommandTimeout",
           "ConfirmationTimeout", "StreamError", "command_name", "result_name"]


def command_name(command: int) -> str:
    """``MAV_CMD_…`` name of a command id (or the number if the dialect does not know it)."""
    entry = mavlink.enums["MAV_CMD"].get(command)
    return entry.name if entry is not None else f"MAV_CMD {command}"


def result_name(result: int) -> str:
    """``MAV_RESULT_…`` name of a COMMAND_ACK result."""
    entry = mavlink.enums["MAV_RESULT"].get(result)
    return entry.name if entry is not None else f"MAV_RESULT {result}"


class VehicleTimeout(LinkError, TimeoutError):
    """No vehicle HEARTBEAT within the timeout."""

    def __init__(self, url: str, timeout_s: float, detail: str = ""):
        self.url = url
        self.timeout_s = timeout_s
        msg = f"no HEARTBEAT from an autopilot on {url} within {timeout_s:g} s"
        super().__init__(msg + (f" ({detail})" if detail else ""))


class CommandDenied(LinkError):
    """The vehicle answered a command with a COMMAND_ACK result other than MAV_RESULT_ACCEPTED."""

    def __init__(self, command: int, result: int, progress: int = 0, result_param2: int = 0,
                 vehicle_says: tuple[str, ...] = (), hint: str = ""):
        self.command = command
        self.result = result
        self.progress = progress
        self.result_param2 = result_param2
        self.vehicle_says = tuple(vehicle_says)  # the STATUSTEXTs the vehicle sent while answering (PX4 says why)
        self.hint = hint
        text = f"{command_name(command)} ({command}) refused: {result_name(result)} ({result})"
        if self.vehicle_says:
            text += "; the vehicle says: " + " | ".join(self.vehicle_says)
        super().__init__(text + (f". {hint}" if hint else ""))

    @property
    def result_name(self) -> str:
        return result_name(self.result)


class CommandTimeout(LinkError, TimeoutError):
    """No COMMAND_ACK for a command after ``attempts`` transmissions."""

    def __init__(self, command: int, attempts: int, timeout_s: float):
        self.command = command
        self.attempts = attempts
        self.timeout_s = timeout_s
        super().__init__(
            f"no COMMAND_ACK for {command_name(command)} ({command}) after {attempts} transmissions "
            f"({timeout_s:g} s each)"
        )


class ConfirmationTimeout(LinkError, TimeoutError):
    """A command was accepted but the HEARTBEAT did not show its effect in time."""


class StreamError(LinkError):
    """A requested MAVLink stream did not arrive, or arrived far below the requested rate."""

    def __init__(self, message: str, report: dict | None = None):
        self.report = report or {}
        super().__init__(message)
