"""The software Pixhawk's own small flight controllers, for the modes it flies itself: Hold (AUTO.LOITER)
and Land (AUTO.LAND), the offboard-loss failsafe actions (:class:`Navigator`; the land detector is
:mod:`plant.pixhawk.land_detector`).

Not the paper's controller and not PX4's: a plain cascaded controller good enough to stop and put
the vehicle down, working from the *estimate* (as PX4's would) and the autopilot's own figures for
its airframe, :class:`plant.pixhawk.airframe.PixhawkAirframe` (the ``pixhawk/*`` properties of the
JSBSim model; the plant never reads the controller's ``airframes/*.toml``).

Multicopter: position (Hold) or horizontal position + descent at MPC_LAND_SPEED (Land) →
velocity → acceleration (+ vertical integral) → thrust vector with a 25° tilt limit → attitude
(P on the quaternion error) → rates (P) → torques ``J α`` → rotor thrusts by inverting the rotor
geometry (thrust and reaction torque per rotor, ``k_q/k_t``) → motor output, normalised linearly in
speed ``u = (rpm - idle) / (max - idle)``.

Fixed wing: wings level (roll P-D on aileron), pitch P-D on elevator, yaw damper on rudder. Hold:
pitch holds the altitude of entry, throttle the airspeed of entry (at least 8 m/s); Land: throttle
idle and a shallow glide (pitch -2°, with a slow integral on the pitch error). Surface signs come
from the airframe's moment signs.
"""

from __future__ import annotations

import math

import numpy as np

from plant.rotations import euler_from_q, quat_mul
from plant.pixhawk.airframe import PixhawkAirframe

G = 9.80665


def _q_from_axes(x, y, z):
    """Quaternion of the rotation whose matrix has columns x, y, z (body axes in NED)."""
    m00, m11, m22 = x[0], y[1], z[2]
    tr = m00 + m11 + m22
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return ((0.25 * s), (y[2] - z[1]) / s, (z[0] - x[2]) / s, (x[1] - y[0]) / s)
    if m00 > m11 and m00 > m22:
        s = math.sqrt(1.0 + m00 - m11 - m22) * 2
        return ((y[2] - z[1]) / s, 0.25 * s, (y[0] + x[1]) / s, (z[0] + x[2]) / s)
    if m11 > m22:
        s = math.sqrt(1.0 + m11 - m00 - m22) * 2
        return ((z[0] - x[2]) / s, (y[0] + x[1]) / s, 0.25 * s, (z[1] + y[2]) / s)
    s = math.sqrt(1.0 + m22 - m00 - m11) * 2
    return ((x[1] - y[0]) / s, (z[0] + x[2]) / s, (z[1] + y[2]) / s, 0.25 * s)


def _clip(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


class MulticopterNav:
    TILT_MAX = math.radians(25.0)

    def __init__(self, af: PixhawkAirframe, output_names):
        self.mass = af.mass_kg
        self.J = af.inertia_kgm2
        self.k_t, self.idle, self.max_rpm = af.k_t, af.idle_rpm, af.max_rpm
        cols, self.out_index = [], []
        for r in af.rotors:
            cols.append((-r.y_m, r.x_m, r.yaw_sign * af.k_q / af.k_t, 1.0))  # τx, τy, τz, thrust per unit T_i
            self.out_index.append(r.output)
        self.B_inv = np.linalg.pinv(np.array(cols).T)
        self.n_out = len(output_names)
        self.hold = (0.0, 0.0, 0.0)
        self.yaw_sp = 0.0
        self.integ = 0.0

    def reset(self, est) -> None:
        self.hold = est.pos_ned_m
        self.yaw_sp = euler_from_q(est.q_nb)[2]
        self.integ = 0.0

    def update(self, est, dt: float, land: bool, land_speed: float) -> list[float]:
        f = self._specific_force(est, dt, land, land_speed)
        fn = math.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2)
        tau = self._torques(est, self._attitude(f, fn))
        return self._motor_outputs(tau, self.mass * fn)

    def _specific_force(self, est, dt: float, land: bool, land_speed: float) -> list[float]:
        """Position (Hold) or descent at ``land_speed`` (Land) -> velocity -> acceleration -> the specific force
        wanted, NED, tilted at most TILT_MAX."""
        p, v = est.pos_ned_m, est.vel_ned_m_s
        vn = _clip(0.8 * (self.hold[0] - p[0]), -2.0, 2.0)
        ve = _clip(0.8 * (self.hold[1] - p[1]), -2.0, 2.0)
        vd = land_speed if land else _clip(1.0 * (self.hold[2] - p[2]), -1.0, 1.0)
        an, ae = _clip(2.0 * (vn - v[0]), -3.0, 3.0), _clip(2.0 * (ve - v[1]), -3.0, 3.0)
        ev = vd - v[2]
        self.integ = _clip(self.integ + 2.0 * ev * dt, -4.0, 6.0)
        ad = _clip(3.0 * ev + self.integ, -4.0, 7.0)  # on the ground this winds thrust down to ~0.3 g
        f = [an, ae, ad - G]
        h_max = math.tan(self.TILT_MAX) * -f[2]
        h = math.hypot(f[0], f[1])
        if h > h_max > 0:
            f[0], f[1] = f[0] * h_max / h, f[1] * h_max / h
        return f

    def _attitude(self, f, fn: float):
        """The attitude whose -z_b points along ``f`` (norm ``fn``), at the yaw held."""
        z = (-f[0] / fn, -f[1] / fn, -f[2] / fn)
        xc = (math.cos(self.yaw_sp), math.sin(self.yaw_sp), 0.0)
        y = (z[1] * xc[2] - z[2] * xc[1], z[2] * xc[0] - z[0] * xc[2], z[0] * xc[1] - z[1] * xc[0])
        yn = math.sqrt(y[0] ** 2 + y[1] ** 2 + y[2] ** 2)
        y = (y[0] / yn, y[1] / yn, y[2] / yn)
        x = (y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0])
        return _q_from_axes(x, y, z)

    def _torques(self, est, q_des) -> list[float]:
        """P on the quaternion error -> rate setpoints -> P on the rates -> torques J alpha."""
        q, w = est.q_nb, est.omega_b_rad_s
        qe = quat_mul((q[0], -q[1], -q[2], -q[3]), q_des)
        s = 2.0 if qe[0] >= 0 else -2.0
        k_att, k_rate = (6.0, 6.0, 2.5), (18.0, 18.0, 6.0)
        rate_sp = [_clip(k_att[i] * s * qe[i + 1], -3.0, 3.0) for i in range(3)]
        return [self.J[i] * k_rate[i] * (rate_sp[i] - w[i]) for i in range(3)]

    def _motor_outputs(self, tau, thrust: float) -> list[float]:
        """Rotor thrusts for (torques, thrust) by the inverted rotor geometry -> normalised motor speeds."""
        t_i = self.B_inv @ np.array([tau[0], tau[1], tau[2], thrust])
        out = [0.0] * self.n_out
        span = self.max_rpm - self.idle
        for k, t in enumerate(t_i):
            rpm = math.sqrt(max(float(t), 0.0) / self.k_t)
            out[self.out_index[k]] = _clip((rpm - self.idle) / span, 0.0, 1.0)
        return out


class FixedWingNav:
    def __init__(self, af: PixhawkAirframe, output_names):
        self.n_out = len(output_names)
        self.motor = list(af.motors)
        self.surf = {s.axis: (s.output, s.sign) for s in af.surfaces}
        self.alt_sp, self.speed_sp = 0.0, 9.0
        self.pitch_integ = 0.0

    def reset(self, est) -> None:
        self.alt_sp = est.alt_msl_m
        self.pitch_integ = 0.0
        v = est.vel_ned_m_s
        self.speed_sp = max(8.0, math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2))

    def update(self, est, dt: float, land: bool, land_speed: float) -> list[float]:
        roll, pitch, _ = euler_from_q(est.q_nb)
        p, q, r = est.omega_b_rad_s
        v = est.vel_ned_m_s
        speed = max(est.airspeed_m_s, math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2), 1.0)
        if land:
            throttle, pitch_sp = 0.0, math.radians(-2.0)
        else:
            pitch_sp = _clip(0.08 * (est.alt_msl_m - self.alt_sp) * -1.0 + 0.05 * v[2] * -1.0 + 0.05,
                             math.radians(-15), math.radians(20))
            throttle = _clip(0.45 + 0.1 * (self.speed_sp - speed), 0.15, 1.0)
        scale = _clip((9.0 / speed) ** 2, 0.2, 4.0)
        self.pitch_integ = _clip(self.pitch_integ + 0.5 * (pitch_sp - pitch) * dt, -0.3, 0.3)
        moment = {0: 1.2 * (0.0 - roll) - 0.15 * p, 1: 1.0 * (pitch_sp - pitch) + self.pitch_integ - 0.15 * q,
                  2: -0.3 * r}
        out = [0.0] * self.n_out
        for i in self.motor:
            out[i] = throttle
        for axis, (idx, sign) in self.surf.items():
            out[idx] = _clip(sign * moment[axis] * scale, -1.0, 1.0)
        return out


def make_nav(af: PixhawkAirframe, output_names):
    if af.kind == "multicopter":
        return MulticopterNav(af, output_names)
    return FixedWingNav(af, output_names)


class Navigator:
    """Hold and Land as the vehicle flies them: the airframe's controller (:func:`make_nav`), started afresh from
    the estimate whenever the vehicle starts flying one of them (:meth:`restart`: the mode was entered, or the
    vehicle armed in it)."""

    def __init__(self, af: PixhawkAirframe, output_names, restart: bool = False):
        self._ctl = make_nav(af, output_names)
        self._zero = [0.0] * len(output_names)
        self._restart = restart

    def restart(self) -> None:
        self._restart = True

    def outputs(self, est, dt: float, land: bool, land_speed_m_s: float, landed: bool) -> list[float]:
        """The outputs for Hold (``land`` false) or Land at ``land_speed_m_s``; zero once landed in Land (spooled
        down, waiting for the auto-disarm)."""
        if self._restart:
            self._ctl.reset(est)
            self._restart = False
        if land and landed:
            return list(self._zero)
        return self._ctl.update(est, dt, land, land_speed_m_s)
