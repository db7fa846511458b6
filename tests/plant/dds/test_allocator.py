"""PX4's control allocation for thrust_and_torque, built from the plant's own model figures: the effectiveness
columns of ActuatorEffectivenessRotors, the pseudo-inverse normalisation (multicopter: a quad X gives PX4's
±0.707 roll/pitch, ±1 yaw, −1 thrust), the fixed wing's surfaces, and FunctionMotors' thrust curve."""

from __future__ import annotations

import math

import numpy as np
import pytest

from plant.physics.model import Plant, PlantConfig
from plant.pixhawk.airframe import from_model
from plant.pixhawk.dds.allocator import ControlAllocator, effectiveness, thrust_curve


def allocator(name):
    plant = Plant(PlantConfig(airframe=name))
    af = from_model(plant.info)
    return af, ControlAllocator(af, plant.output_names)


def test_quad_effectiveness_is_the_rotor_geometry_in_newtons():
    af, al = allocator("quadrotor")
    b = effectiveness(af, 4)
    ct = af.k_t * af.max_rpm ** 2
    for r in af.rotors:  # [ct (p x a) - ct km a ; ct a], a = -z
        col = b[:, r.output]
        assert col == pytest.approx([-ct * r.y_m, ct * r.x_m, r.yaw_sign * af.k_q * af.max_rpm ** 2, 0, 0, -ct])


def test_quad_mix_is_normalised_as_px4_does():
    af, al = allocator("quadrotor")
    m = al.mix
    assert np.abs(m[:, :2]) == pytest.approx(np.full((4, 2), math.sqrt(0.5)), rel=1e-6)
    assert np.abs(m[:, 2]) == pytest.approx(np.ones(4)) and m[:, 5] == pytest.approx(-np.ones(4))
    assert not m[:, 3:5].any()  # no lateral thrust on a quad
    hover = al.allocate((0, 0, -0.5), (0, 0, 0))
    assert hover.outputs == pytest.approx([0.5] * 4) and hover.unallocated == pytest.approx(0.0, abs=1e-12)
    roll = al.allocate((0, 0, -0.5), (0.1, 0, 0)).outputs  # roll right: the left rotors (y < 0) push harder
    left = [r.output for r in af.rotors if r.y_m < 0]
    assert all(roll[i] > 0.5 for i in left) and sum(roll) == pytest.approx(2.0)


def test_fixed_wing_surfaces_take_their_moment_sign_and_the_motor_the_thrust():
    af, al = allocator("agile_fixed_wing")
    a = al.allocate((0.6, 0.0, 0.0), (0.2, -0.1, 0.3))
    expect = [0.0] * 4
    expect[af.motors[0]] = 0.6
    for s in af.surfaces:
        expect[s.output] = s.sign * (0.2, -0.1, 0.3)[s.axis]
    assert a.outputs == pytest.approx(expect) and a.unallocated == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("f", [0.0, 0.3, 1.0])
def test_thrust_curve_inverts_px4s_model(f):
    for x in (0.0, 0.1, 0.5, 0.9, 1.0):
        u = f * x * x + (1 - f) * x
        assert thrust_curve(u, f) == pytest.approx(x, abs=1e-9)
    assert thrust_curve(-0.25, 0.5) == pytest.approx(-(math.sqrt(3) - 1) / 2)  # the negative branch
