"""Sect. 3.4 gain conditions (control/gains_check.py); the check-gains command: tests/cli/test_check_gains.py."""

import numpy as np
import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.control.gains_check import check_conditions, closed_loop_eigenvalues


@pytest.mark.parametrize("name", ["quadrotor", "agile_fixed_wing"])
def test_table3_gains_pass(name):
    af = load_airframe(name)
    assert all(c.holds for c in check_conditions(af))
    eig42, eig51 = closed_loop_eigenvalues(af)
    assert max(z.real for z in eig51) < 0.0  # hover: asymptotically stable (Sect. 3.4.4–3.4.5)
    assert max(z.real for z in eig42) <= 1e-12  # level flight: Lyapunov stable (λ1 = 0, Eq. 43)


def test_eigenvalues_match_closed_forms():
    af = load_airframe("quadrotor")
    g, m, fc = af.gains, af.mass_kg, af.fc_max_n
    eig42, _ = closed_loop_eigenvalues(af)
    lam34 = (-g.K_pd * fc + np.sqrt(complex(-fc * (4 * g.K_pp * m - g.K_pd ** 2 * fc)))) / (2 * m)  # Eq. (45)
    assert any(abs(z - lam34) < 1e-9 for z in eig42)
    assert any(abs(z + g.K_v / m) < 1e-9 for z in eig42)  # Eq. (44)
    assert any(abs(z) < 1e-12 for z in eig42)  # Eq. (43)


def test_kpd_0_2_fails_for_quadrotor():
    af = load_airframe("quadrotor")
    conds = {c.name: c for c in check_conditions(af, af.gains.with_values(K_pd=0.2))}
    assert not conds["position"].holds  # the command says so too: tests/cli/test_check_gains.py


def test_other_conditions_can_fail():
    af = load_airframe("quadrotor")
    conds = {c.name: c for c in check_conditions(af, af.gains.with_values(K_v=10.0))}
    assert not conds["height"].holds
    conds = {c.name: c for c in check_conditions(af, af.gains.with_values(K_ap=[110, -1, 110]))}
    assert not conds["attitude_p"].holds
    conds = {c.name: c for c in check_conditions(af, af.gains.with_values(K_ad=[20, 20, -1]))}
    assert not conds["attitude_d"].holds
