"""Fly a mission over a MAVLink session: event-driven, one control step per new state.

The loop only moves data: a new state from the link goes to the control step (step.py: reference, controller,
allocation — Sect. 3–4), its actuator signals to the link, its record to the log (csvlog.py) and the status line;
the failsafes (failsafes.py) decide when to stop. The same loop runs in lockstep SIL and on hardware; dt comes
from the states' own timestamps. On SIGINT/SIGTERM the caller's ``finally`` leaves offboard and flushes and
closes the logs; exit status 128 + signal: 130 for SIGINT, 143 for SIGTERM (:class:`Terminated`).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

from ..airframe import Airframe
from ..frames import qconj, qmul, rotation_angle
from ..missions.loader import Mission
from .csvlog import FlightLog
from .failsafes import left_offboard, non_finite, over_time, state_gap
from .record import StepRecord
from .step import Command, ControlStep, MissionDone, NonFinite

__all__ = ["FlightAborted", "FlightResult", "StatusLine", "Terminated", "fly_mission", "interrupt_exit",
           "status_text"]


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised (by the CLI's handler) as a KeyboardInterrupt so that every path that handles Ctrl-C —
    leave offboard, flush and close the logs, write the report — handles it the same way. Only the exit
    status differs: 128 + signal number, 143 for SIGTERM (130 for SIGINT)."""

    signal_name = "SIGTERM"
    exit_code = 143


def interrupt_exit(exc: KeyboardInterrupt) -> tuple[str, int]:
    """(signal name, exit status) for an interrupt: SIGTERM → 143 when it is a :class:`Terminated`,
    else SIGINT → 130."""
    return getattr(exc, "signal_name", "SIGINT"), getattr(exc, "exit_code", 130)


class FlightAborted(RuntimeError):
    """The flight stopped before the mission's end (failsafe); ``reason`` says why."""

    def __init__(self, reason: str):
        self.reason = reason
        super().__init__(reason)


@dataclass
class FlightResult:
    completed: bool
    abort_reason: str | None
    sim_time_s: float
    wall_time_s: float
    steps: int
    latencies_us: list = field(default_factory=list)
    dt_s: list = field(default_factory=list)


class StatusLine:
    """One live status line on a terminal; on a pipe only the segment changes are printed."""

    def __init__(self, stream=sys.stderr, period_s: float = 0.25):
        self.stream, self.period_s = stream, period_s
        self.tty = hasattr(stream, "isatty") and stream.isatty()
        self._next = 0.0

    def update(self, text: str) -> None:
        if not self.tty:
            return
        now = time.monotonic()
        if now >= self._next:
            self._next = now + self.period_s
            self.stream.write("\r\x1b[K" + text)
            self.stream.flush()

    def event(self, text: str) -> None:
        if self.tty:
            self.stream.write("\r\x1b[K")
        self.stream.write(text + "\n")
        self.stream.flush()


def fly_mission(link, mission: Mission, airframe: Airframe, log: FlightLog, *, status: StatusLine | None = None,
                max_sim_time_s: float = 600.0) -> FlightResult:
    """Run the mission's segments on ``link`` (a connected, armed session in OFFBOARD). Returns when the
    last segment is done, or raises :class:`FlightAborted` (the partial result is in ``exc.result``)."""
    status = status or StatusLine()
    step = ControlStep(mission, airframe)
    result = FlightResult(False, None, 0.0, 0.0, 0)
    wall0 = time.perf_counter()
    try:
        while True:
            event = link.wait_state(timeout_s=mission.state_timeout_s)
            _abort_if(state_gap(event, mission.state_timeout_s))
            _abort_if(left_offboard(link.vehicle))
            outcome = step.update(event.state.time_s, event.state)
            for started in outcome.started:
                status.event(f"[{started.t_s:7.2f} s] segment {started.index + 1}/{started.count}: "
                             f"{started.name} ({started.kind})")
            if isinstance(outcome, Command):
                sent_ns = link.send_actuators(outcome.signals)
                record = outcome.record
                record.latency_us = (sent_ns - event.arrival_ns) / 1000.0
                log.write(record)
                _count(result, record, wall0)  # once logged: the report's steps are the CSV's rows
                if status.tty:
                    status.update(status_text(step, record, result))
                _abort_if(over_time(record.t_s, max_sim_time_s))
            elif isinstance(outcome, MissionDone):
                result.completed = True
                return result
            elif isinstance(outcome, NonFinite):
                link.send_actuators(outcome.signals)
                raise FlightAborted(non_finite(outcome.reason))
            # Stale: a repeated or reordered sample, nothing new to act on
    except FlightAborted as exc:
        result.abort_reason = exc.reason
        exc.result = result
        raise
    except KeyboardInterrupt as exc:  # SIGINT, or SIGTERM turned into one by the CLI: keep what was flown
        result.abort_reason = f"interrupted ({interrupt_exit(exc)[0]})"
        exc.result = result
        raise
    finally:
        result.wall_time_s = time.perf_counter() - wall0


def _abort_if(reason: str | None) -> None:
    if reason is not None:
        raise FlightAborted(reason)


def _count(result: FlightResult, record: StepRecord, wall0: float) -> None:
    result.latencies_us.append(record.latency_us)
    result.dt_s.append(record.dt_s)
    result.steps += 1
    result.sim_time_s = record.t_s
    result.wall_time_s = time.perf_counter() - wall0


def status_text(step: ControlStep, record: StepRecord, result: FlightResult) -> str:
    """The live status line: segment, phase, flight time, position and attitude errors, real-time factor."""
    st, ref = record.state, record.reference
    position_error_m = math.dist(st.p_i, ref.p_i)
    attitude_error_deg = math.degrees(rotation_angle(qmul(qconj(st.q), ref.q)))
    rtf = result.sim_time_s / result.wall_time_s if result.wall_time_s > 0 else 0.0
    name = step.sequence.segments[record.segment].name
    return (f"{name:<10} {record.phase:<9} t={record.t_s:6.2f}s  pos err {position_error_m:5.2f} m  "
            f"att err {attitude_error_deg:6.1f}°  {rtf:5.1f}× real time")
