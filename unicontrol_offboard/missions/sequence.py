"""A mission's segments flown one after another: which segment is active at a vehicle time, and the reference
(p_i^ref, q^ref, v_r^ref, ω_r^ref of Sect. 3) it gives. Pure: no I/O, no clock of its own.

A segment is done by its own rule (``Segment.done``: a duration, a distance, a finished flip); the next one then
begins at that same state, with the context the one before leaves (line, hold position, heading), so a
mission's maneuvers join up as Sect. 5 flies them. Several segments may begin at one state (a zero-length one).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..control.types import Reference, State
from .segments import Segment, SegmentContext


@dataclass(frozen=True, slots=True)
class SegmentStart:
    """A segment begun: its index among ``count``, its name and kind, and when (vehicle time since the first state)."""

    index: int
    count: int
    name: str
    kind: str
    t_s: float


class SegmentSequence:
    """The active segment of a mission and the hand-over to the next. Works on its own copies of the segments
    (they keep run-time state), so the mission it was built from can be flown again."""

    def __init__(self, segments: list[Segment], hover_pitch_rad: float):
        if not segments:
            raise ValueError("a segment sequence needs at least one segment")
        self.segments = tuple(replace(s) for s in segments)
        self.hover_pitch_rad = hover_pitch_rad
        self.index = -1  # nothing begun yet
        self.t0_s = 0.0  # vehicle time at which the active segment began
        self.t_first_s = 0.0  # vehicle time of the first state

    @property
    def active(self) -> Segment:
        return self.segments[self.index]

    def start(self, time_s: float, state: State) -> SegmentStart:
        """Begin the first segment at the flight's first state."""
        self.t_first_s = time_s
        return self._begin(0, time_s, SegmentContext(state, self.hover_pitch_rad))

    def advance(self, time_s: float, state: State) -> tuple[SegmentStart, ...] | None:
        """Hand over from each segment that is done at ``time_s`` to the next; the segments begun (usually none),
        or None when the last one is done: the mission is."""
        started: tuple[SegmentStart, ...] = ()
        seg, t_seg = self.segments[self.index], time_s - self.t0_s
        while seg.done(t_seg, state):
            if self.index + 1 >= len(self.segments):
                return None
            started += (self._begin(self.index + 1, time_s, seg.context_after(state)),)
            seg, t_seg = self.segments[self.index], 0.0
        return started

    def reference(self, time_s: float, state: State) -> Reference:
        """The active segment's reference at ``time_s``."""
        return self.active.reference(time_s - self.t0_s, state)

    def _begin(self, index: int, time_s: float, ctx: SegmentContext) -> SegmentStart:
        self.index, self.t0_s = index, time_s
        seg = self.segments[index]
        seg.begin(ctx)
        return SegmentStart(index, len(self.segments), seg.name, seg.kind, time_s - self.t_first_s)
