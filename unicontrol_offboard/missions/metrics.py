"""Flight metrics for reports (issue #4 §5), computed from the control-rate log.

Angles in degrees: Euler roll/pitch/yaw of the *estimated* attitude minus those of the *unaugmented*
reference attitude, wrapped to ±180°. The maneuver window is the span of the segments marked
``maneuver = true``. ``altitude_drop_m`` looks from the maneuver start to the end of the flight (the
quadrotor keeps falling for a moment after its flip ends); ``settled_*`` is the window from 2 s after the
maneuver to the end. ``max_attitude_error_deg`` is the angle of the rotation from the reference attitude to the
estimated one (any attitude: Euler roll and yaw are degenerate with the nose vertical, a hanging fixed-wing's);
``max_tilt_error_deg`` (given the airframe's thrust axis ``force_axis_b``) the angle between the thrust axis and
the reference's, whatever the rotation about it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..frames import to_inertial


def euler_deg(q: np.ndarray) -> np.ndarray:
    q0, q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    roll = np.arctan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2))
    pitch = np.arcsin(np.clip(2 * (q0 * q2 - q3 * q1), -1.0, 1.0))
    yaw = np.arctan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3))
    return np.degrees(np.stack([roll, pitch, yaw], axis=1))


def wrap_deg(a: np.ndarray) -> np.ndarray:
    return (a + 180.0) % 360.0 - 180.0


def _nose_heading_deg(q: np.ndarray) -> np.ndarray:
    q0, q1, q2, q3 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    n_x = 1 - 2 * (q2 * q2 + q3 * q3)
    n_y = 2 * (q1 * q2 + q0 * q3)
    return np.degrees(np.arctan2(n_y, n_x))


def _max3(err: np.ndarray) -> dict:
    if err.size == 0:
        return {"roll": math.nan, "pitch": math.nan, "yaw": math.nan}
    m = np.abs(err).max(axis=0)
    return {"roll": float(m[0]), "pitch": float(m[1]), "yaw": float(m[2])}


def roll_lag_s(t: np.ndarray, roll_deg: np.ndarray, roll_ref_deg: np.ndarray, max_lag_s: float = 0.5) -> float:
    """Lag τ ≥ 0 of the roll angle behind its reference: the shift that best aligns the unwrapped angle
    φ(t) with φ_ref(t − τ), i.e. maximises their cross-correlation ⟨φ, φ_ref(· − τ)⟩ corrected for the
    energy of the overlapping part (least-squares alignment). Resolution: one sample (5 ms at 200 Hz)."""
    if t.size < 10:
        return math.nan
    dt = float(np.median(np.diff(t)))
    grid = np.arange(t[0], t[-1], dt)
    a = np.interp(grid, t, np.unwrap(np.radians(roll_deg)))
    b = np.interp(grid, t, np.unwrap(np.radians(roll_ref_deg)))
    a, b = a - a[0], b - b[0]
    best, best_k = np.inf, 0
    for k in range(0, min(int(max_lag_s / dt), grid.size // 2) + 1):
        d = a[k:] - b[: b.size - k]
        c = float(np.dot(d, d)) / d.size
        if c < best:
            best, best_k = c, k
    return best_k * dt


@dataclass(frozen=True)
class Window:
    """The maneuver window: the first and last logged samples of the segments marked ``maneuver = true``."""

    i0: int
    i1: int
    t0: float
    t1: float

    @classmethod
    def of(cls, t: np.ndarray, maneuver: np.ndarray) -> "Window | None":
        if not maneuver.any():
            return None
        i0 = int(np.argmax(maneuver))
        i1 = int(len(maneuver) - np.argmax(maneuver[::-1]) - 1)
        return cls(i0, i1, float(t[i0]), float(t[i1]))

    @property
    def span(self) -> slice:
        return slice(self.i0, self.i1 + 1)


def compute_metrics(log: dict, kind: str, force_axis_b=None) -> dict:
    """``log``: arrays t (N), p_i (N,3), p_ref (N,3), q (N,4), q_ref (N,4), omega_b (N,3), maneuver (N bool).
    ``kind``: the maneuver segment's kind (selects the kind-specific metrics, ``KIND_METRICS``). ``force_axis_b``:
    the airframe's thrust axis in the body (Table 1), for ``max_tilt_error_deg`` (left out without it)."""
    w = Window.of(log["t"], log["maneuver"].astype(bool))
    if w is None:
        return {"error": "the maneuver never started"}
    out = {"maneuver_start_s": w.t0, "maneuver_duration_s": w.t1 - w.t0}
    out.update(attitude_metrics(log, w, force_axis_b))
    out.update(position_metrics(log, w))
    if kind in KIND_METRICS:
        out.update(KIND_METRICS[kind](log, w))
    return out


def attitude_metrics(log: dict, w: Window, force_axis_b=None) -> dict:
    """Euler errors in the window and once settled (2 s after it), the attitude error's rotation angle and, given
    the thrust axis, the tilt error."""
    t, q, q_ref = log["t"], log["q"], log["q_ref"]
    out: dict = {}
    err = wrap_deg(euler_deg(q) - euler_deg(q_ref))
    out["max_euler_error_deg"] = _max3(err[w.span])
    dot = np.abs(np.einsum("ij,ij->i", q[w.span], q_ref[w.span]))  # |cos(angle / 2)|, either sign of q
    out["max_attitude_error_deg"] = float(np.degrees(2.0 * np.arccos(np.clip(dot, 0.0, 1.0))).max())
    if force_axis_b is not None:  # the thrust axis's angle from the reference's (the tilt, whatever the twist)
        a_now = np.stack(to_inertial(q[w.span].T, force_axis_b), axis=1)  # (frames.py works on columns too)
        a_ref = np.stack(to_inertial(q_ref[w.span].T, force_axis_b), axis=1)
        cos_t = np.clip(np.einsum("ij,ij->i", a_now, a_ref), -1.0, 1.0)
        out["max_tilt_error_deg"] = float(np.degrees(np.arccos(cos_t)).max())
    settled = t >= w.t1 + 2.0
    out["settled_euler_error_deg"] = _max3(err[settled])
    out["settled_window_s"] = float(t[-1] - (w.t1 + 2.0)) if settled.any() else 0.0
    return out


def position_metrics(log: dict, w: Window) -> dict:
    """Altitude drop from the maneuver's start to the end of the flight, position errors in the window and at the
    end, and the return time: after the maneuver, until the position error stays below 0.5 m."""
    t, p, p_ref = log["t"], log["p_i"], log["p_ref"]
    out: dict = {}
    z0 = float(p[w.i0, 2])
    out["altitude_drop_m"] = float(max(0.0, (p[w.i0:, 2] - z0).max()))
    pos_err = np.linalg.norm(p - p_ref, axis=1)
    out["max_position_error_m"] = float(pos_err[w.span].max())
    out["final_position_error_m"] = float(pos_err[-1])
    after = np.nonzero(t > w.t1)[0]
    ret = math.nan
    if after.size:
        bad = np.nonzero(pos_err[after] >= 0.5)[0]
        if bad.size == 0:
            ret = 0.0
        elif bad[-1] + 1 < after.size:
            ret = float(t[after[bad[-1] + 1]] - w.t1)
    out["return_time_s"] = ret
    return out


def rolling_flip_metrics(log: dict, w: Window) -> dict:
    """Sect. 5.3.1–5.3.2: the roll angle completed (integrated body rate p) and the time to 350°."""
    t, wx = log["t"], log["omega_b"][:, 0]
    ang = np.concatenate(([0.0], np.cumsum(0.5 * (wx[1:] + wx[:-1]) * np.diff(t))))
    ang = np.degrees(ang - ang[w.i0])
    done = np.nonzero((ang >= 350.0) & (t >= w.t0))[0]
    return {"roll_completed_deg": float(ang[w.i0:].max()),
            "flip_time_s": float(t[done[0]] - w.t0) if done.size else math.nan}


def line_metrics(log: dict, w: Window) -> dict:
    """A line or a rolling harrier (Sect. 5.3.3): cross-track and altitude errors, the roll's lag behind its
    reference, the distance flown."""
    t, p, p_ref, q, q_ref = log["t"], log["p_i"], log["p_ref"], log["q"], log["q_ref"]
    out: dict = {}
    d = p - p_ref
    if "line_cross_m" in log:  # signed distance from the line itself (also while turning onto it)
        cross = np.asarray(log["line_cross_m"], dtype=float)
    else:
        h = np.radians(log.get("line_heading_deg", np.zeros(len(t))))
        cross = -d[:, 0] * np.sin(h) + d[:, 1] * np.cos(h)
    out["max_cross_track_error_m"] = float(np.abs(cross[w.span]).max())
    out["max_altitude_error_m"] = float(np.abs(d[w.span, 2]).max())
    out["roll_lag_s"] = roll_lag_s(t[w.span], euler_deg(q)[w.span, 0], euler_deg(q_ref)[w.span, 0])
    along = p[w.i1] - p[w.i0]
    out["distance_m"] = float(math.hypot(along[0], along[1]))
    return out


def turnaround_metrics(log: dict, w: Window) -> dict:
    """The aggressive turnaround (Sect. 5.3.4): heading change, travel, altitude, and the paper's timeline — "the
    pitch estimate climbs up to 90° at t = 0.3 s" (then falls as the nose goes over), "inverted level flight at
    t = 0.6 s" (our reference's switch to the roll-out), "rolls into level flight by t = 1 s" (turnaround_time_s)."""
    t, p, q = log["t"], log["p_i"], log["q"]
    out: dict = {}
    head = _nose_heading_deg(q)
    h0 = float(head[w.i0])
    out["heading_change_deg"] = float(abs(wrap_deg(np.array([head[w.i1] - h0]))[0]))
    c, s = math.cos(math.radians(h0)), math.sin(math.radians(h0))
    d = p[w.span] - p[w.i0]
    fwd = d[:, 0] * c + d[:, 1] * s
    lat = -d[:, 0] * s + d[:, 1] * c
    out["forward_travel_m"] = float(fwd.max())
    out["lateral_travel_m"] = float(np.abs(lat).max())
    out["altitude_change_m"] = float(np.abs(d[:, 2]).max())
    out["altitude_gain_m"] = float(-d[:, 2].min())
    euler = euler_deg(q[w.span])
    k = int(np.argmax(euler[:, 1]))
    out["pitch_peak_deg"], out["pitch_peak_time_s"] = float(euler[k, 1]), float(t[w.i0 + k] - w.t0)
    phases = log.get("phase")
    ro = [i for i in range(w.i0, w.i1 + 1) if phases[i] == "roll_out"] if phases is not None else []
    out["roll_out_start_s"] = float(t[ro[0]] - w.t0) if ro else math.nan
    # turned around: nose within 15° of the reversed heading and wings within 30° of level, and staying so
    ok = (np.abs(wrap_deg(head[w.span] - h0 - 180.0)) <= 15.0) & (np.abs(euler[:, 0]) <= 30.0)
    bad = np.nonzero(~ok)[0]
    if bad.size == 0:
        out["turnaround_time_s"] = 0.0
    elif bad[-1] + 1 < ok.size:
        out["turnaround_time_s"] = float(t[w.i0 + bad[-1] + 1] - w.t0)
    else:
        out["turnaround_time_s"] = math.nan
    return out


KIND_METRICS = {  # the maneuver segment's kind → its own metrics, besides the attitude and position ones
    "rolling_flip": rolling_flip_metrics,
    "line": line_metrics,
    "rolling_harrier": line_metrics,
    "turnaround": turnaround_metrics,
}


def lookup(metrics: dict, dotted: str):
    cur = metrics
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return None
        cur = cur[part]
    return cur
