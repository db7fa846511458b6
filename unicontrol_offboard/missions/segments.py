"""Reference generators: each mission segment produces the reference pose and twist
(p_i^ref, q^ref, v_r^ref, ω_r^ref) of Sect. 3 from the time since it began and the vehicle's state.

Positions are NED metres in the vehicle's local frame (PX4's LOCAL_POSITION_NED origin). Headings are
yaw angles (rad, from north). Segments that "hold the start values" read them from the state at the
moment they begin — which produces the reference steps at t = 0 the paper describes (Sect. 5.3.1, 5.3.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..control.types import Reference, State
from .capture import TurnCapture
from ..frames import Vec3, euler_from_q, q_from_euler, qconj, qmul, rotation_angle, to_body, to_inertial


@dataclass
class LineRef:
    """A straight horizontal line: origin (NED), heading ψ, altitude = origin's. Only the cross-track and
    altitude positions are referenced: p_ref is the projection of the vehicle on the line."""

    origin: Vec3
    heading_rad: float

    def project(self, p: Vec3) -> tuple[Vec3, float, float]:
        """(p_ref, along-track distance, signed cross-track error)."""
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        dn, de = p[0] - self.origin[0], p[1] - self.origin[1]
        along = dn * c + de * s
        cross = -dn * s + de * c
        return (self.origin[0] + along * c, self.origin[1] + along * s, self.origin[2]), along, cross


@dataclass
class SegmentContext:
    """What a segment sees when it begins: the state, and the line and hover attitude left by the one before."""

    state: State
    hover_pitch_rad: float  # 0 for a quadrotor; 90° for a fixed-wing hanging on its propeller
    line: LineRef | None = None
    hold_position: Vec3 | None = None
    hold_yaw_rad: float | None = None  # the heading a holding segment (hover, takeoff, flip) kept: a following
    # hover keeps it too, as it keeps hold_position, instead of re-reading it from an attitude that has drifted


def heading_of(q, hover_pitch_rad: float) -> float:
    """Nose heading: yaw of the body x axis, or (near the vertical) of the belly, body +z: an aircraft that
    pitched up to hang on its propeller from flight along ψ faces its belly along ψ (``q_from_euler(0, 90°, ψ)``),
    so a hover segment begun in a hang keeps that attitude instead of asking for a 180° torque roll."""
    nose = to_inertial(q, (1.0, 0.0, 0.0))
    if math.hypot(nose[0], nose[1]) > 0.3:
        return math.atan2(nose[1], nose[0])
    belly = to_inertial(q, (0.0, 0.0, 1.0)) if hover_pitch_rad > 0.0 else nose
    return math.atan2(belly[1], belly[0]) if math.hypot(belly[0], belly[1]) > 1e-6 else euler_from_q(q)[2]


@dataclass
class Segment:
    kind: str
    name: str
    params: dict
    position_control: bool = True
    maneuver: bool = False
    gains: dict = field(default_factory=dict)
    # runtime
    phase: str = ""
    t_done: float | None = None

    def begin(self, ctx: SegmentContext) -> None:
        self.ctx = ctx
        st = ctx.state
        self.p0 = st.p_i
        self.heading0 = heading_of(st.q, ctx.hover_pitch_rad)
        self.phase = self.kind
        self.t_done = None
        getattr(self, "_begin_" + self.kind, lambda: None)()

    def reference(self, t: float, st: State) -> Reference:
        return getattr(self, "_ref_" + self.kind)(t, st)

    def done(self, t: float, st: State) -> bool:
        d = self.params.get("duration_s")
        if d is not None and t >= d:
            return True
        fn = getattr(self, "_done_" + self.kind, None)
        return bool(fn and fn(t, st))

    def context_after(self, st: State) -> SegmentContext:
        return SegmentContext(st, self.ctx.hover_pitch_rad, getattr(self, "line", self.ctx.line),
                              getattr(self, "hold", None), getattr(self, "yaw", None))

    # --- hover / hold ------------------------------------------------------------------------
    def _begin_hover(self) -> None:
        p = self.params.get("position_m")
        self.hold = tuple(p) if p is not None else (self.ctx.hold_position or self.p0)
        yaw = self.params.get("yaw_deg")
        if yaw is not None:
            self.yaw = math.radians(yaw)
        else:
            self.yaw = self.ctx.hold_yaw_rad if self.ctx.hold_yaw_rad is not None else self.heading0
        self.q_hover = q_from_euler(0.0, self.ctx.hover_pitch_rad, self.yaw)

    def _ref_hover(self, t: float, st: State) -> Reference:
        return Reference(p_i=self.hold, q=self.q_hover, position_control=self.position_control)

    # --- takeoff / climb ---------------------------------------------------------------------
    def _begin_takeoff(self) -> None:
        self._begin_hover()
        alt = float(self.params["altitude_m"])
        self.target = (self.hold[0], self.hold[1], -alt)
        self.z0 = self.p0[2]
        self.rate = float(self.params.get("climb_rate_m_s", 1.5))

    def _ref_takeoff(self, t: float, st: State) -> Reference:
        span = self.target[2] - self.z0
        dz = max(-abs(span), min(abs(span), math.copysign(self.rate * t, span)))
        z = self.z0 + dz
        vz = 0.0 if abs(dz) >= abs(span) else math.copysign(self.rate, span)
        v_r = to_body(self.q_hover, (0.0, 0.0, vz))
        self.hold = (self.target[0], self.target[1], z)
        return Reference(p_i=self.hold, q=self.q_hover, v_r=v_r, position_control=self.position_control)

    def _done_takeoff(self, t: float, st: State) -> bool:
        settle = float(self.params.get("settle_s", 1.0))
        return t * self.rate >= abs(self.target[2] - self.z0) + settle * self.rate

    # --- rolling flip (Sect. 5.3.1–5.3.2) ----------------------------------------------------
    def _begin_rolling_flip(self) -> None:
        self.hold = self.p0  # position held at the start value (the step of Fig. 15)
        self.yaw = self.heading0
        self.w_max = math.radians(float(self.params["max_rate_deg_s"]))
        self.acc = math.radians(float(self.params["acceleration_deg_s2"]))
        total = 2.0 * math.pi * float(self.params.get("turns", 1.0))
        t_acc = self.w_max / self.acc
        ang_acc = 0.5 * self.acc * t_acc * t_acc
        if 2.0 * ang_acc > total:  # triangular profile: never reaches w_max
            t_acc = math.sqrt(total / self.acc)
            self.w_max, ang_acc = self.acc * t_acc, 0.5 * total
        self.t_acc, self.ang_acc, self.total = t_acc, ang_acc, total
        self.t_coast = (total - 2.0 * ang_acc) / self.w_max
        self.duration = 2.0 * t_acc + self.t_coast

    def roll_profile(self, t: float) -> tuple[float, float]:
        """(roll angle, roll rate): constant acceleration, coast at max rate, constant deceleration."""
        a, w, ta, tc = self.acc, self.w_max, self.t_acc, self.t_coast
        if t <= 0.0:
            return 0.0, 0.0
        if t < ta:
            return 0.5 * a * t * t, a * t
        if t < ta + tc:
            return self.ang_acc + w * (t - ta), w
        if t < self.duration:
            td = self.duration - t
            return self.total - 0.5 * a * td * td, a * td
        return self.total, 0.0

    def _ref_rolling_flip(self, t: float, st: State) -> Reference:
        phi, rate = self.roll_profile(t)
        flipping = t < self.duration
        self.phase = "flip" if flipping else "recover"
        pc = self.position_control if flipping else True
        q = q_from_euler(math.remainder(phi, 2 * math.pi), 0.0, self.yaw)
        return Reference(p_i=self.hold, q=q, omega_r=(rate, 0.0, 0.0), position_control=pc)

    def _done_rolling_flip(self, t: float, st: State) -> bool:
        return t >= self.duration + float(self.params.get("recover_s", 0.0))

    # --- straight line / level flight ---------------------------------------------------------
    def _begin_line(self) -> None:
        if self.params.get("origin", "start") == "previous" and self.ctx.line is not None:
            self.line = self.ctx.line
        else:
            heading = self.params.get("heading_deg")
            self.line = LineRef(self.p0, math.radians(heading) if heading is not None else self.heading0)
        self.speed = float(self.params["speed_m_s"])
        self.pitch = math.radians(float(self.params.get("pitch_deg", 0.0)))
        self.roll_rate = math.radians(float(self.params.get("roll_rate_deg_s", 0.0)))
        self.distance = self.params.get("distance_m")
        _, self.along0, _ = self.line.project(self.p0)
        self.hold = None
        # a fixed-wing turns onto a line by banking (capture.py); a rolling line or a quadrotor never needs to
        bank = self.params.get("turn_bank_deg", 45.0)
        self.capture = (TurnCapture(bank_max_rad=math.radians(bank))
                        if self.ctx.hover_pitch_rad > 0.0 and self.roll_rate == 0.0 and bank > 0.0 else None)
        self.line_phases = (self.kind, "capture")  # the logged phase: tracking the line / turning onto it

    def _ref_line(self, t: float, st: State) -> Reference:
        p_ref, _, cross = self.line.project(st.p_i)
        if self.capture is not None:
            v = st.v_b
            turn = self.capture.update(t, self.line.heading_rad, cross, heading_of(st.q, self.ctx.hover_pitch_rad),
                                       math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
            if turn is not None:
                # horizontal position is not referenced while turning onto the line (only its altitude); the
                # log's line columns keep the cross-track error measurable (metrics.py)
                self.phase = self.line_phases[1]
                bank, psi, rate = turn
                q = q_from_euler(bank, self.pitch, psi)
                v_r = to_body(q, (self.speed * math.cos(psi), self.speed * math.sin(psi), 0.0))
                return Reference(p_i=(st.p_i[0], st.p_i[1], self.line.origin[2]), q=q, v_r=v_r,
                                 omega_r=to_body(q, (0.0, 0.0, rate)), position_control=self.position_control)
            self.phase = self.line_phases[0]
        phi = math.remainder(self.roll_rate * t, 2 * math.pi)
        q = q_from_euler(phi, self.pitch, self.line.heading_rad)
        h = self.line.heading_rad
        v_r = to_body(q, (self.speed * math.cos(h), self.speed * math.sin(h), 0.0))
        return Reference(p_i=p_ref, q=q, v_r=v_r, omega_r=(self.roll_rate, 0.0, 0.0),
                         position_control=self.position_control)

    def _done_line(self, t: float, st: State) -> bool:
        if self.distance is None:
            return False
        _, along, _ = self.line.project(st.p_i)
        return along - self.along0 >= float(self.distance)

    # --- rolling harrier (Sect. 5.3.3): a line at a constant roll rate ------------------------
    _begin_rolling_harrier = _begin_line
    _ref_rolling_harrier = _ref_line
    _done_rolling_harrier = _done_line

    # --- aggressive turnaround (Sect. 5.3.4) --------------------------------------------------
    def _begin_turnaround(self) -> None:
        self.hold = self.p0
        self.speed = float(self.params["exit_speed_m_s"])
        self.pitch = math.radians(float(self.params.get("exit_pitch_deg", 0.0)))
        self.switch_pitch = math.radians(float(self.params.get("switch_pitch_deg", 45.0)))
        self.inverted_tol = math.radians(float(self.params.get("inverted_tolerance_deg", 30.0)))
        self.new_heading = self.heading0 + math.pi
        self.line = LineRef(self.p0, self.new_heading)
        self.q_hover = q_from_euler(0.0, math.pi / 2, self.heading0)
        self.q_inverted = q_from_euler(math.pi, self.pitch, self.new_heading)
        self.q_level = q_from_euler(0.0, self.pitch, self.new_heading)
        self.q_heading = q_from_euler(0.0, 0.0, self.new_heading)
        # the 180° roll-out: "shortest" is the paper's step to level flight, which the attitude law (Eq. 13) takes
        # the shorter way round — from inverted that is either way, decided by a few degrees of attitude;
        # "positive"/"negative" always rolls that way (roll_out_reference)
        self.roll_out_sign = ROLL_OUT_SIGNS[self.params.get("roll_out_direction", "shortest")]
        self.roll_out_lead = math.radians(float(self.params.get("roll_out_lead_deg", 120.0)))
        # once flying again after the roll-out (airspeed back to level_speed), the exit is an ordinary line
        # onto the reversed heading — with the coordinated-turn capture if gusts have left it far off
        self.level_speed = float(self.params.get("level_speed_m_s", 0.75 * self.speed))
        self.roll_rate = 0.0
        bank = self.params.get("turn_bank_deg", 45.0)
        self.capture = TurnCapture(bank_max_rad=math.radians(bank)) if bank > 0.0 else None
        self.line_phases = ("level", "level_capture")
        self.phase = "pitch_up"

    def _ref_turnaround(self, t: float, st: State) -> Reference:
        if self.phase == "pitch_up":
            nose = to_inertial(st.q, (1.0, 0.0, 0.0))
            if math.asin(max(-1.0, min(1.0, -nose[2]))) > self.switch_pitch:
                self.phase = "inverted"
        if self.phase == "inverted":
            if rotation_angle(qmul(qconj(st.q), self.q_inverted)) < self.inverted_tol:
                self.phase = "roll_out"
        if self.phase == "roll_out":
            v = st.v_b
            if v[0] * v[0] + v[1] * v[1] + v[2] * v[2] >= self.level_speed * self.level_speed:
                self.phase = "level"
        if self.phase in ("level", "level_capture"):
            return self._ref_line(t, st)
        if self.phase == "pitch_up":
            return Reference(p_i=self.hold, q=self.q_hover, position_control=self.position_control)
        q = self.q_inverted if self.phase == "inverted" else self.roll_out_reference(st.q)
        p_ref, _, _ = self.line.project(st.p_i)
        h = self.new_heading
        v_r = to_body(q, (self.speed * math.cos(h), self.speed * math.sin(h), 0.0))
        return Reference(p_i=p_ref, q=q, v_r=v_r, position_control=self.position_control)

    def roll_out_reference(self, q_now) -> tuple:
        """The roll-out's reference attitude. With a roll-out direction, while the wings are more than 90° from
        level (roll φ about the reversed heading) the reference is level pitch and heading at a roll
        ``roll_out_lead`` ahead of the aircraft's in that direction (never past level), so the attitude
        error's roll part is well short of 180° and Eq. (13)'s shorter way is that direction; within 90° of
        level it is level flight itself (also with the nose within 20° of vertical, where the roll angle is
        ill-defined). Which way is better is the airframe's: the McFoamy rolls out far
        better at a negative roll rate, the way its propeller's reaction torque rolls it
        (missions/fw_aggressive_turnaround.toml)."""
        if not self.roll_out_sign:
            return self.q_level
        phi, theta, _ = euler_from_q(qmul(qconj(self.q_heading), q_now))
        if math.cos(phi) >= 0.0 or abs(theta) > ROLL_OUT_MAX_PITCH_RAD:
            return self.q_level  # upright enough, or nose near vertical where a roll angle means little
        to_level = (-self.roll_out_sign * phi) % (2.0 * math.pi)  # roll still to go, the chosen way
        return q_from_euler(phi + self.roll_out_sign * min(self.roll_out_lead, to_level), self.pitch,
                            self.new_heading)


ROLL_OUT_SIGNS = {"shortest": 0.0, "positive": 1.0, "negative": -1.0}
ROLL_OUT_MAX_PITCH_RAD = math.radians(70.0)  # the one-way roll-out's roll reference only below this pitch

SEGMENT_KINDS = {
    "hover": ("duration_s",),
    "takeoff": ("altitude_m",),
    "rolling_flip": ("max_rate_deg_s", "acceleration_deg_s2"),
    "line": ("speed_m_s",),
    "rolling_harrier": ("speed_m_s", "roll_rate_deg_s", "distance_m"),
    "turnaround": ("exit_speed_m_s", "duration_s"),
}
SEGMENT_OPTIONAL = {
    "hover": ("position_m", "yaw_deg"),
    "takeoff": ("climb_rate_m_s", "settle_s", "duration_s"),
    "rolling_flip": ("turns", "recover_s", "duration_s"),
    "line": ("pitch_deg", "heading_deg", "origin", "distance_m", "duration_s", "roll_rate_deg_s",
             "turn_bank_deg"),
    "rolling_harrier": ("pitch_deg", "heading_deg", "origin", "duration_s"),
    "turnaround": ("exit_pitch_deg", "switch_pitch_deg", "inverted_tolerance_deg", "level_speed_m_s",
                   "turn_bank_deg", "roll_out_direction", "roll_out_lead_deg"),
}
