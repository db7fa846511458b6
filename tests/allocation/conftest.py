"""Shared fixtures for the allocation tests: airframes, allocators and wrenches of a sensible size."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from unicontrol_offboard.airframe import load_airframe
from unicontrol_offboard.allocation import make_allocator
from unicontrol_offboard.frames import GRAVITY_M_S2

KINDS = ("quadrotor", "agile_fixed_wing", "tailsitter", "flapping_wing", "tilt_wing")


@functools.lru_cache(maxsize=None)
def airframe(name: str):
    return load_airframe(name)


def weight(af) -> float:
    return af.mass_kg * GRAVITY_M_S2


def moment_authority(alloc) -> np.ndarray:
    """Per axis, the moment if every output moved half its range in its most useful direction
    (effectiveness at the hover operating point)."""
    b = alloc.effectiveness_matrix(alloc.hover_operating_point())
    half = (np.array(alloc.hi) - np.array(alloc.lo)) / 2.0
    return np.abs(b[1:]) @ half


def modest_wrenches(alloc, n: int, seed: int = 0, moment_fraction: float = 0.05):
    """``n`` wrenches (f, m) no limit should touch: force 0.7–1.1 m g, moments ±fraction of authority."""
    rng = np.random.default_rng(seed)
    auth = moment_authority(alloc)
    w = weight(alloc.airframe)
    out = []
    for _ in range(n):
        f = float(rng.uniform(0.7, 1.1) * w)
        m = tuple(float(v) for v in rng.uniform(-1.0, 1.0, 3) * moment_fraction * auth)
        out.append((f, m))
    return out


def random_wrenches(alloc, n: int, seed: int = 1, scale: float = 3.0):
    """Wrenches from hopeless to gentle: force 0–1.5 f_max, moments ±scale × authority."""
    rng = np.random.default_rng(seed)
    auth = moment_authority(alloc)
    fmax = alloc.airframe.fc_max_n
    out = []
    for _ in range(n):
        f = float(rng.uniform(0.0, 1.5) * fmax)
        m = tuple(float(v) for v in rng.uniform(-1.0, 1.0, 3) * scale * auth * rng.uniform(0.0, 1.0))
        out.append((f, m))
    return out


def assert_within_limits(alloc, res, tol: float = 1e-9) -> None:
    for x, lo, hi, name in zip(res.variables, alloc.lo, alloc.hi, res.names):
        span = hi - lo
        assert lo - tol * span <= x <= hi + tol * span, f"{name}: {x} outside [{lo}, {hi}]"


@pytest.fixture(params=KINDS)
def kind(request) -> str:
    return request.param


@pytest.fixture
def alloc(kind):
    return make_allocator(airframe(kind))


def hover_rpm(af) -> float:
    return math.sqrt(weight(af) / len(af.rotors) / af.propeller.k_t(0.0))
