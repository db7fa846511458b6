"""Fly a mission over a MAVLink session: event-driven, one control step per new state.

Each new state runs controller → allocation → send (Sect. 3–4), so the same loop runs in lockstep SIL and
on hardware. dt comes from the states' own timestamps. Failsafes:

* no new state for longer than ``state_timeout_s`` (default 100 ms) → stop commanding, abort;
* a non-finite value anywhere (state, controller, allocation) → send the safe output (motors idle,
  surfaces neutral), abort;
* SIGINT/SIGTERM → leave offboard, flush and close the logs (the caller's ``finally``); exit status
  128 + signal: 130 for SIGINT, 143 for SIGTERM (:class:`Terminated`).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

from ..airframe import Airframe
from ..allocation import make_allocator
from ..control import NonFiniteInputError, UnifiedController
from ..frames import qconj, qmul, rotation_angle
from ..missions.loader import Mission
from ..missions.segments import SegmentContext
from .csvlog import FlightLog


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


def safe_output(airframe: Airframe) -> tuple[float, ...]:
    """Motors at idle (0), surfaces neutral (0): what the link sends when something is wrong."""
    return tuple(0.0 for _ in airframe.outputs)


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
    ctl = UnifiedController(airframe, gains=airframe.gains.with_values(**mission.gains))
    base_gains = ctl.gains
    alloc = make_allocator(airframe)
    safe = safe_output(airframe)
    segs = mission.segments
    hover_pitch = math.pi / 2 if airframe.force_axis_b[0] > 0.5 else 0.0
    res = FlightResult(False, None, 0.0, 0.0, 0)
    wall0 = time.perf_counter()
    t_first = t_prev = None
    k = -1
    seg = None
    seg_t0 = 0.0
    last_heading = 0.0

    def begin(i: int, st, ctx: SegmentContext | None):
        nonlocal seg, seg_t0, k
        k, seg, seg_t0 = i, segs[i], st.time_s
        seg.begin(ctx or SegmentContext(st, hover_pitch))
        ctl.gains = base_gains.with_values(**seg.gains) if seg.gains else base_gains
        status.event(f"[{st.time_s - t_first:7.2f} s] segment {i + 1}/{len(segs)}: {seg.name} ({seg.kind})")

    try:
        while True:
            ev = link.wait_state(timeout_s=mission.state_timeout_s)
            if ev is None:
                raise FlightAborted(f"state stream gap: no new state for {mission.state_timeout_s * 1000:.0f} ms")
            st = ev.state
            v = link.vehicle
            if not v.offboard or not v.armed:
                # a pilot took over, a failsafe flies the vehicle, or it disarmed: stop commanding at once
                # (streaming on would also hand a PX4 back to OFFBOARD as soon as its failsafe clears)
                raise FlightAborted(f"the vehicle left OFFBOARD: now {v.mode}" + ("" if v.armed else ", disarmed"))
            if t_first is None:  # the first state is acted on at once (a lockstep plant waits for us)
                t_first = st.time_s
                t_prev = st.time_s - 1.0 / mission.control_rate_hz
                begin(0, st, None)
            dt = st.time_s - t_prev
            if dt <= 0.0:
                continue  # a repeated or reordered sample: nothing new to act on
            t_prev = st.time_s
            t_seg = st.time_s - seg_t0
            while seg.done(t_seg, st):
                if k + 1 >= len(segs):
                    res.completed = True
                    return res
                ctx = seg.context_after(st)
                begin(k + 1, st, ctx)
                t_seg = 0.0
            ref = seg.reference(t_seg, st)
            try:
                out = ctl.update(st, ref, dt)
                a = alloc.allocate(out.f_c, out.m_c, st.v_b, dt)
                u = a.normalized
                if not all(math.isfinite(x) for x in u):
                    raise NonFiniteInputError(f"allocation produced a non-finite output {u!r}")
            except NonFiniteInputError as exc:
                link.send_actuators(safe)
                raise FlightAborted(f"non-finite value: {exc}") from None
            sent_ns = link.send_actuators(u)
            lat_us = (sent_ns - ev.arrival_ns) / 1000.0
            line = getattr(seg, "line", None)
            cross = math.nan
            if line is not None:
                last_heading = math.degrees(line.heading_rad)
                cross = line.project(st.p_i)[2]  # from the line itself, whatever p_ref is (capture.py)
            t_rel = st.time_s - t_first
            row = [round(t_rel, 6), dt, k, seg.phase or seg.kind, int(seg.maneuver),
                   *st.p_i, *st.v_b, *st.q, *st.omega_b, *ref.p_i, *ref.q, *ref.v_r, *ref.omega_r,
                   int(ref.position_control), *out.q_ref_aug, *out.theta, *out.e_b, out.f_c, *out.m_c,
                   a.achieved_force, *a.achieved_moment, int(a.saturated), last_heading, cross, round(lat_us, 1)]
            for phys, norm, sat in zip(a.signals, u, a.saturated_flags):
                row += [phys, norm, int(sat)]
            log.append(row)
            res.latencies_us.append(lat_us)  # counted once logged: the report's steps are the CSV's rows
            res.dt_s.append(dt)
            res.steps += 1
            res.sim_time_s = t_rel
            res.wall_time_s = time.perf_counter() - wall0
            if status.tty:
                perr = math.dist(st.p_i, ref.p_i)
                aerr = math.degrees(rotation_angle(qmul(qconj(st.q), ref.q)))
                rtf = res.sim_time_s / res.wall_time_s if res.wall_time_s > 0 else 0.0
                status.update(f"{seg.name:<10} {seg.phase or seg.kind:<9} t={t_rel:6.2f}s  pos err {perr:5.2f} m  "
                              f"att err {aerr:6.1f}°  {rtf:5.1f}× real time")
            if t_rel > max_sim_time_s:
                raise FlightAborted(f"mission exceeded {max_sim_time_s:.0f} s of flight")
    except FlightAborted as exc:
        res.abort_reason = exc.reason
        exc.result = res
        raise
    except KeyboardInterrupt as exc:  # SIGINT, or SIGTERM turned into one by the CLI: keep what was flown
        res.abort_reason = f"interrupted ({interrupt_exit(exc)[0]})"
        exc.result = res
        raise
    finally:
        res.wall_time_s = time.perf_counter() - wall0
