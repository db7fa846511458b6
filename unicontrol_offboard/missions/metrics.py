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


def compute_metrics(log: dict, kind: str, force_axis_b=None) -> dict:
    """``log``: arrays t (N), p_i (N,3), p_ref (N,3), q (N,4), q_ref (N,4), omega_b (N,3), maneuver (N bool).
    ``kind``: the maneuver segment's kind (selects the kind-specific metrics). ``force_axis_b``: the airframe's
    thrust axis in the body (Table 1), for ``max_tilt_error_deg`` (left out without it)."""
    t, p, p_ref, q, q_ref = log["t"], log["p_i"], log["p_ref"], log["q"], log["q_ref"]
    man = log["maneuver"].astype(bool)
    out: dict = {}
    if not man.any():
        return {"error": "the maneuver never started"}
    i0 = int(np.argmax(man))
    i1 = int(len(man) - np.argmax(man[::-1]) - 1)
    t0, t1 = float(t[i0]), float(t[i1])
    out["maneuver_start_s"], out["maneuver_duration_s"] = t0, t1 - t0
    err = wrap_deg(euler_deg(q) - euler_deg(q_ref))
    out["max_euler_error_deg"] = _max3(err[i0:i1 + 1])
    dot = np.abs(np.einsum("ij,ij->i", q[i0:i1 + 1], q_ref[i0:i1 + 1]))  # |cos(angle / 2)|, either sign of q
    out["max_attitude_error_deg"] = float(np.degrees(2.0 * np.arccos(np.clip(dot, 0.0, 1.0))).max())
    if force_axis_b is not None:  # the thrust axis's angle from the reference's (the tilt, whatever the twist)
        a_now = np.stack(to_inertial(q[i0:i1 + 1].T, force_axis_b), axis=1)  # (frames.py works on columns too)
        a_ref = np.stack(to_inertial(q_ref[i0:i1 + 1].T, force_axis_b), axis=1)
        cos_t = np.clip(np.einsum("ij,ij->i", a_now, a_ref), -1.0, 1.0)
        out["max_tilt_error_deg"] = float(np.degrees(np.arccos(cos_t)).max())
    settled = t >= t1 + 2.0
    out["settled_euler_error_deg"] = _max3(err[settled])
    out["settled_window_s"] = float(t[-1] - (t1 + 2.0)) if settled.any() else 0.0
    z0 = float(p[i0, 2])
    out["altitude_drop_m"] = float(max(0.0, (p[i0:, 2] - z0).max()))
    pos_err = np.linalg.norm(p - p_ref, axis=1)
    out["max_position_error_m"] = float(pos_err[i0:i1 + 1].max())
    out["final_position_error_m"] = float(pos_err[-1])
    after = np.nonzero(t > t1)[0]
    ret = math.nan
    if after.size:
        bad = np.nonzero(pos_err[after] >= 0.5)[0]
        if bad.size == 0:
            ret = 0.0
        elif bad[-1] + 1 < after.size:
            ret = float(t[after[bad[-1] + 1]] - t1)
    out["return_time_s"] = ret  # time after the maneuver until the position error stays < 0.5 m

    if kind == "rolling_flip":
        wx = log["omega_b"][:, 0]
        ang = np.concatenate(([0.0], np.cumsum(0.5 * (wx[1:] + wx[:-1]) * np.diff(t))))
        ang = np.degrees(ang - ang[i0])
        done = np.nonzero((ang >= 350.0) & (t >= t0))[0]
        out["roll_completed_deg"] = float(ang[i0:].max())
        out["flip_time_s"] = float(t[done[0]] - t0) if done.size else math.nan

    if kind in ("line", "rolling_harrier"):
        d = p - p_ref
        if "line_cross_m" in log:  # signed distance from the line itself (also while turning onto it)
            cross = np.asarray(log["line_cross_m"], dtype=float)
        else:
            h = np.radians(log.get("line_heading_deg", np.zeros(len(t))))
            cross = -d[:, 0] * np.sin(h) + d[:, 1] * np.cos(h)
        out["max_cross_track_error_m"] = float(np.abs(cross[i0:i1 + 1]).max())
        out["max_altitude_error_m"] = float(np.abs(d[i0:i1 + 1, 2]).max())
        e_now = euler_deg(q)[i0:i1 + 1, 0]
        e_ref = euler_deg(q_ref)[i0:i1 + 1, 0]
        out["roll_lag_s"] = roll_lag_s(t[i0:i1 + 1], e_now, e_ref)
        along = p[i1] - p[i0]
        out["distance_m"] = float(math.hypot(along[0], along[1]))

    if kind == "turnaround":
        head = _nose_heading_deg(q)
        h0 = float(head[i0])
        out["heading_change_deg"] = float(abs(wrap_deg(np.array([head[i1] - h0]))[0]))
        c, s = math.cos(math.radians(h0)), math.sin(math.radians(h0))
        d = p[i0:i1 + 1] - p[i0]
        fwd = d[:, 0] * c + d[:, 1] * s
        lat = -d[:, 0] * s + d[:, 1] * c
        out["forward_travel_m"] = float(fwd.max())
        out["lateral_travel_m"] = float(np.abs(lat).max())
        out["altitude_change_m"] = float(np.abs(d[:, 2]).max())
        out["altitude_gain_m"] = float(-d[:, 2].min())
        # the paper's timeline (Sect. 5.3.4): "the pitch estimate climbs up to 90° at t = 0.3 s" (then falls as the
        # nose goes over), "inverted level flight at t = 0.6 s" (our reference's switch to the roll-out),
        # "rolls into level flight by t = 1 s" (turnaround_time_s)
        elev = euler_deg(q[i0:i1 + 1])[:, 1]
        k = int(np.argmax(elev))
        out["pitch_peak_deg"], out["pitch_peak_time_s"] = float(elev[k]), float(t[i0 + k] - t0)
        phases = log.get("phase")
        ro = [i for i in range(i0, i1 + 1) if phases[i] == "roll_out"] if phases is not None else []
        out["roll_out_start_s"] = float(t[ro[0]] - t0) if ro else math.nan
        # turned around: nose within 15° of the reversed heading and wings within 30° of level, and staying so
        rel = np.abs(wrap_deg(head[i0:i1 + 1] - h0 - 180.0))
        roll = np.abs(euler_deg(q[i0:i1 + 1])[:, 0])
        ok = (rel <= 15.0) & (roll <= 30.0)
        bad = np.nonzero(~ok)[0]
        if bad.size == 0:
            out["turnaround_time_s"] = 0.0
        elif bad[-1] + 1 < ok.size:
            out["turnaround_time_s"] = float(t[i0 + bad[-1] + 1] - t0)
        else:
            out["turnaround_time_s"] = math.nan
    return out


def lookup(metrics: dict, dotted: str):
    cur = metrics
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return None
        cur = cur[part]
    return cur
