"""Shared fixtures: a Session listening on a free loopback UDP port and a FakeVehicle sending to it."""

from __future__ import annotations

import contextlib

import pytest

from unicontrol_offboard.link import Session

from .fake_vehicle import FakeVehicle, UdpIO

TEST_RATE_HZ = 100.0  # stream rate in tests: high enough to be realistic, light on a loaded 2-core machine


@contextlib.contextmanager
def vehicle_pair(session_kwargs=None, **vehicle_kwargs):
    """Yield ``(session, vehicle)``: the session listens on udp://127.0.0.1:0 (PX4 → offboard direction)."""
    session = Session.open("udp://127.0.0.1:0", **(session_kwargs or {}))
    port = session.transport.local_address[1]
    vehicle = FakeVehicle(UdpIO(("127.0.0.1", port)), **vehicle_kwargs).start()
    try:
        yield session, vehicle
    finally:
        try:
            session.close()
        finally:
            vehicle.stop()


@pytest.fixture
def pair():
    with vehicle_pair() as p:
        yield p


@pytest.fixture
def connected():
    with vehicle_pair() as (session, vehicle):
        session.connect(timeout_s=5.0)
        yield session, vehicle
