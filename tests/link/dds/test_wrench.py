"""--output wrench: our (f^c, m^c) normalised so that PX4's allocator turns it back into the actuator values
it came from. PX4's math is reimplemented here from its sources, independently of the link:
ActuatorEffectivenessRotors::computeEffectivenessMatrix (column [ct (p × a) − ct km a; ct a]),
ControlAllocationPseudoInverse: mix = geninv(B), updateControlAllocationMatrixScale (normalize_rpy),
normalizeControlAllocationMatrix (columns / scale, |entry| < 1e-3 → 0), allocate (α = mix (c − trim))."""

import math

import numpy as np
import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.link.dds.wrench import WrenchNormalisation, WrenchOutputError, collective_thrust


def px4_mix(params):
    """PX4's normalised mix for CA_ROTORi_* params (independent of unicontrol_offboard.link.dds.wrench)."""
    cols = []
    for r in params:
        a = np.array([r["AX"], r["AY"], r["AZ"]]) / math.sqrt(r["AX"] ** 2 + r["AY"] ** 2 + r["AZ"] ** 2)
        p = np.array([r["PX"], r["PY"], r["PZ"]])
        m = r["CT"] * np.cross(p, a) - r["CT"] * r["KM"] * a
        cols.append(list(m) + list(r["CT"] * a))
    mix = np.linalg.pinv(np.array(cols).T)
    n = mix.shape[0]
    nr = sum(abs(mix[i, 0]) > 1e-3 for i in range(n))
    npch = sum(abs(mix[i, 1]) > 1e-3 for i in range(n))
    rp = max(math.sqrt(sum(mix[:, 0] ** 2) / (nr / 2)), math.sqrt(sum(mix[:, 1] ** 2) / (npch / 2)))
    scale = [rp, rp, max(mix[:, 2])]
    z = [abs(x) for x in mix[:, 5] if abs(x) > 1.2e-7]
    sz = sum(z) / len(z)
    for k in (0, 1):
        nz = [abs(x) for x in mix[:, 3 + k] if abs(x) > 1.2e-7]
        scale.append(sum(nz) / len(nz) if nz else sz)
    scale.append(sz)
    mix = mix / np.array(scale)
    mix[np.abs(mix) < 1e-3] = 0.0
    return mix


@pytest.mark.parametrize("alpha", [(0.5, 0.5, 0.5, 0.5), (0.5, 0.55, 0.48, 0.52), (0.3, 0.7, 0.6, 0.35),
                                   (0.9, 0.1, 0.2, 0.8)])
def test_px4_allocator_gives_back_the_actuators(alpha):
    af = load_airframe("quadrotor")
    w = WrenchNormalisation(af)
    p = af.propeller
    # known PX4 actuator values α (relative thrust) → our normalised signals → the wrench they make (Eq. 63)
    u = [(math.sqrt(a) * p.max_rpm - p.idle_rpm) / (p.max_rpm - p.idle_rpm) for a in alpha]
    f_c, m_c = w.wrench_of_controls(u)
    thrust, torque = w.normalise(f_c, m_c)
    c = np.array(list(torque) + list(thrust))
    back = px4_mix(w.rotor_parameters) @ c
    assert np.allclose(back, alpha, atol=2e-3), (back, alpha)  # 1e-3 zeroing of the mix is PX4's own
    assert thrust[0] == 0.0 and thrust[1] == 0.0
    assert thrust[2] == pytest.approx(-f_c / af.fc_max_n)  # T_z = −f^c / (n ct): 1 = every motor at full thrust


def test_parameters_are_the_airframe_geometry():
    af = load_airframe("quadrotor")
    rows = WrenchNormalisation(af).rotor_parameters
    assert [(r["PX"], r["PY"]) for r in rows] == [tuple(x.position_m[:2]) for x in af.rotors]
    assert all(r["AZ"] == -1.0 and r["CT"] == pytest.approx(af.fc_max_n / 4) for r in rows)
    # our spin +1 (reaction torque +k_q f̂_b = −k_q ẑ) is PX4's CW rotor: KM < 0
    assert [math.copysign(1, r["KM"]) for r in rows] == [-x.spin for x in af.rotors]


@pytest.mark.parametrize("name", ["tilt_wing", "tailsitter", "agile_fixed_wing", "flapping_wing"])
def test_surfaces_refused_with_the_reason(name):
    with pytest.raises(WrenchOutputError, match="CA_SV_CSn_TRQ"):
        WrenchNormalisation(load_airframe(name))


def test_collective_thrust_for_the_land_detector():
    af = load_airframe("quadrotor")
    collective = collective_thrust(af)
    assert collective([1.0] * 4) == pytest.approx([0.0, 0.0, -1.0])
    p = af.propeller
    assert collective([0.0] * 4)[2] == pytest.approx(-(p.idle_rpm / p.max_rpm) ** 2)
    tw = load_airframe("tilt_wing")
    assert collective_thrust(tw)([1.0] * 8 + [0.3, -0.3]) == pytest.approx([-x for x in [-c for c in tw.force_axis_b]])
