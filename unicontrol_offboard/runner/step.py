"""One control step of a mission, pure: (vehicle time, state estimate) → actuator signals and the log record.

Everything between a new state and its actuator message (Fig. 2): the mission's segment sequence gives the
reference; the unified controller (control/) turns it into the position controller's Θ (Eq. 6) and augmented
reference q̄_ref (Eq. 8), the force controller's f_c (Eqs. 9–11) and the attitude controller's e_b (Eqs. 12–13)
and m_c (Eq. 14); the airframe's allocation (allocation/, Sect. 4) turns (f_c, m_c) into actuator signals. No
I/O and no clock: dt comes from the states' own timestamps, so the same step runs in lockstep SIL, on hardware
and in a test against a plant stepped in process (tests/runner/test_step.py).

:meth:`ControlStep.update` answers with one of four outcomes: :class:`Command` (send its signals, log its
record), :class:`Stale` (a repeated or reordered sample: nothing to do), :class:`MissionDone`, or
:class:`NonFinite` (NaN/inf in the state, the reference, the controller or the allocation: send its safe signals
and abort — a NaN never reaches an actuator).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..airframe import Airframe
from ..allocation import make_allocator
from ..control import NonFiniteInputError, State, UnifiedController
from ..control.types import require_finite
from ..missions.loader import Mission
from ..missions.sequence import SegmentSequence, SegmentStart
from .record import StepRecord


@dataclass(slots=True)
class Command:
    """Send ``signals`` (normalised, airframe output order); ``record`` is the step's log record."""

    signals: tuple[float, ...]
    record: StepRecord
    started: tuple[SegmentStart, ...] = ()  # segments begun at this state


@dataclass(slots=True)
class Stale:
    """The state's time is not after the last one acted on (a repeated or reordered sample): nothing new."""

    time_s: float
    last_time_s: float
    started: tuple[SegmentStart, ...] = ()


@dataclass(slots=True)
class MissionDone:
    """The last segment is done at this state (flight time ``t_s``); nothing is commanded for it."""

    t_s: float
    started: tuple[SegmentStart, ...] = ()


@dataclass(slots=True)
class NonFinite:
    """A NaN or inf in the state or computed from it (``reason`` says where): send ``signals``, the safe output,
    and abort."""

    reason: str
    signals: tuple[float, ...]
    started: tuple[SegmentStart, ...] = ()


def safe_output(airframe: Airframe) -> tuple[float, ...]:
    """Motors at idle (0), surfaces neutral (0): what the link sends when something is wrong."""
    return tuple(0.0 for _ in airframe.outputs)


def hover_pitch_rad(airframe: Airframe) -> float:
    """The pitch at which the airframe hovers: 90° when its thrust axis is the body x axis (a fixed-wing hanging
    on its propeller, a tailsitter), else 0 (a quadrotor)."""
    return math.pi / 2 if airframe.force_axis_b[0] > 0.5 else 0.0


def non_finite_state(time_s: float, state: State) -> str | None:
    """Why the state cannot be acted on (a NaN or inf in its time or a field), or None."""
    p, v, q, w = state.p_i, state.v_b, state.q, state.omega_b
    if math.isfinite(time_s + p[0] + p[1] + p[2] + v[0] + v[1] + v[2] + q[0] + q[1] + q[2] + q[3] + w[0] + w[1]
                     + w[2]):  # one sum: NaN and inf propagate through it
        return None
    try:
        require_finite("state time", (time_s,))
        for name in ("p_i", "v_b", "q", "omega_b"):
            require_finite(f"state.{name}", getattr(state, name))
    except NonFiniteInputError as exc:
        return str(exc)
    return "state values overflow"


class ControlStep:
    """A mission flown by one airframe, one state at a time: built from (mission, airframe), it owns the segment
    sequence, the controller (with the mission's and each segment's gains over the airframe's) and the
    allocation."""

    def __init__(self, mission: Mission, airframe: Airframe):
        self.airframe = airframe
        self.controller = UnifiedController(airframe, gains=airframe.gains.with_values(**mission.gains))
        self.mission_gains = self.controller.gains
        self.allocator = make_allocator(airframe)
        self.safe_signals = safe_output(airframe)
        self.sequence = SegmentSequence(mission.segments, hover_pitch_rad(airframe))
        self.first_period_s = 1.0 / mission.control_rate_hz  # dt of the first step: no state before it
        self.last_time_s: float | None = None  # of the last state acted on
        self.line_heading_deg = 0.0  # the latest line's heading, kept after its segment ends (the log's column)

    def update(self, time_s: float, state: State) -> Command | Stale | MissionDone | NonFinite:
        """Act on the state estimate taken at vehicle time ``time_s`` (normally ``state.time_s``)."""
        bad = non_finite_state(time_s, state)
        if bad is not None:
            return NonFinite(bad, self.safe_signals)
        started: tuple[SegmentStart, ...] = ()
        if self.last_time_s is None:  # the first state is acted on at once (a lockstep plant waits for us)
            self.last_time_s = time_s - self.first_period_s
            started = (self.sequence.start(time_s, state),)
            self._segment_gains()
        dt = time_s - self.last_time_s
        if dt <= 0.0:
            return Stale(time_s, self.last_time_s)
        self.last_time_s = time_s
        begun = self.sequence.advance(time_s, state)
        if begun is None:
            return MissionDone(time_s - self.sequence.t_first_s, started)
        if begun:
            started += begun
            self._segment_gains()
        return self._command(time_s, state, dt, started)

    def _command(self, time_s: float, state: State, dt: float, started: tuple) -> Command | NonFinite:
        """Reference → controller → allocation, checked for non-finite values, and the record of it."""
        seq = self.sequence
        ref = seq.reference(time_s, state)
        try:
            out = self.controller.update(state, ref, dt)
            alloc = self.allocator.allocate(out.f_c, out.m_c, state.v_b, dt)
        except NonFiniteInputError as exc:
            return NonFinite(str(exc), self.safe_signals, started)
        u = alloc.normalized
        if not math.isfinite(sum(u)):
            return NonFinite(f"allocation produced a non-finite output {u!r}", self.safe_signals, started)
        seg = seq.active
        line = getattr(seg, "line", None)
        if line is not None:
            self.line_heading_deg = math.degrees(line.heading_rad)
        record = StepRecord(time_s - seq.t_first_s, dt, seq.index, seg.phase or seg.kind, seg.maneuver, state, ref,
                            out, alloc, self.line_heading_deg, line)
        return Command(u, record, started)

    def _segment_gains(self) -> None:
        """The active segment's own gains over the mission's (Sect. 5.3.2's case 2 changes gains mid-flight)."""
        seg_gains = self.sequence.active.gains
        self.controller.gains = self.mission_gains.with_values(**seg_gains) if seg_gains else self.mission_gains
