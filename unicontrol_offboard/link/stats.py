"""The session's counters: mavio's frame counters (the parser shares them) and what the session itself counts."""

from __future__ import annotations

from dataclasses import dataclass

from mavio.framing import FrameStats


@dataclass
class LinkStats(FrameStats):
    """Counters of one session (all monotonic). The frame counters (``frames_in``, ``bad_frames``, …) are
    :class:`mavio.framing.FrameStats`'; the parser increments them."""

    bytes_in: int = 0
    bytes_out: int = 0
    foreign_frames: int = 0  # from systems/components other than the locked vehicle
    heartbeats_in: int = 0
    heartbeats_out: int = 0
    statustexts_in: int = 0
    states: int = 0
    states_superseded: int = 0  # newer state arrived before the caller took the older one
    states_nonfinite: int = 0
    odometry_frame_unsupported: int = 0
    actuator_msgs: int = 0
    controls_nonfinite: int = 0  # NaN/inf control values replaced by the safe value
    controls_clipped: int = 0  # values outside [-1, 1] clipped
    commands: int = 0
    command_retries: int = 0
    tlog_frames: int = 0
