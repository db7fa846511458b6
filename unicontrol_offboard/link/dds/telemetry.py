"""The DDS link's telemetry: VehicleOdometry → StateEvent (wait_state), VehicleStatus / VehicleLandDetected /
VehicleControlMode → the vehicle view, and the stream check of request_streams.

PX4 streams ``vehicle_odometry`` on its own (dds_topics.yaml ``rate_limit: 100.`` — at most 100 Hz, EKF2's
rate): there is nothing to ask for over DDS, so ``request_streams`` measures what arrives, on the vehicle's
clock, and refuses less than ``min_fraction`` (45 %) of the rate asked for, capped at that 100 Hz. ``vehicle_status`` comes on change and at ~2 Hz; the view is
updated from it before the next state is handed out (obligation 8: each take reads every reader).
"""

from __future__ import annotations

import time

from ..errors import StreamError
from ..interface import StateEvent
from .vehicle import OdometryReader

BRIDGE_ODOMETRY_HZ = 100.0  # dds_topics.yaml: /fmu/out/vehicle_odometry rate_limit 100


class DdsTelemetry:
    """Owns the state waiting to be handed out, the latest state and the odometry reader."""

    def __init__(self, core, *, latest_only: bool = True):
        self._core, self._stats = core, core.stats
        self._odometry = OdometryReader()
        self.latest_only = latest_only
        self._pending: StateEvent | None = None
        self.latest: StateEvent | None = None
        self._measure: list | None = None
        core.subscribe("vehicle_odometry", self._on_odometry)
        core.subscribe("vehicle_status", self._on_status)
        core.subscribe("vehicle_land_detected", self._on_land_detected)
        core.subscribe("vehicle_control_mode", self._on_control_mode)

    def _on_odometry(self, odo, arrival_ns: int) -> None:
        st, reader = self._stats, self._odometry
        state = reader.state(odo)
        st.odometry_frame_unsupported = reader.unsupported_frames
        if state is None:
            return
        st.states_nonfinite = reader.nonfinite
        time_us = odo.timestamp_sample or odo.timestamp
        if self.latest is not None and time_us == self.latest.time_us:
            st.states_repeated += 1
        st.states += 1
        if self._pending is not None:
            st.states_superseded += 1
        self._pending = self.latest = StateEvent(state, arrival_ns, int(time_us), "VehicleOdometry", st.states)
        if self._measure is not None:
            self._measure.append(time_us)

    def _on_status(self, status, arrival_ns: int) -> None:
        v = self._core.vehicle
        v.nav_state, v.arming_state = int(status.nav_state), int(status.arming_state)
        v.statuses += 1
        v.last_status_s = time.monotonic()
        self._stats.statuses_in += 1

    def _on_land_detected(self, sample, arrival_ns: int) -> None:
        self._core.vehicle.landed = bool(sample.landed)
        self._stats.land_detected_in += 1

    def _on_control_mode(self, sample, arrival_ns: int) -> None:
        self._core.vehicle.allocation_enabled = bool(sample.flag_control_allocation_enabled)
        self._stats.control_modes_in += 1

    # ------------------------------------------------------------------ states

    def take_pending(self) -> StateEvent | None:
        ev, self._pending = self._pending, None
        return ev

    def wait_state(self, timeout_s: float) -> StateEvent | None:
        core = self._core
        if self._pending is None:
            deadline = time.monotonic() + timeout_s
            while self._pending is None:
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    core.receive()  # a last look at what is already queued
                    if self._pending is None:
                        return None
                    break
                core.pump(remaining)
        elif self.latest_only:
            core.receive()
        ev, self._pending = self._pending, None
        return ev

    # ------------------------------------------------------------------ the stream check

    def request_streams(self, rate_hz: float = 200.0, *, check_s: float = 1.0, min_fraction: float = 0.45,
                        **_ignored) -> dict:
        """Measure VehicleOdometry for ``check_s`` (module docstring); StreamError below ``min_fraction``."""
        report = {"requested_hz": rate_hz, "streams": {}, "driver": "VehicleOdometry", "refused": {}, "trimmed": []}
        if check_s <= 0.0:
            return report
        self._measure = []
        try:
            self._core.wait_for(lambda: False, check_s)
        finally:
            stamps, self._measure = self._measure, None
        n = len(stamps)
        span = (stamps[-1] - stamps[0]) * 1e-6 if n > 1 else 0.0
        hz = (n - 1) / span if span > 0.0 else n / check_s
        report["streams"]["VehicleOdometry"] = {"count": n, "rate_hz": hz, "wall_rate_hz": n / check_s}
        if n < 3 or hz < min_fraction * min(rate_hz, BRIDGE_ODOMETRY_HZ):
            raise StreamError(
                f"{self._core.url.text}: VehicleOdometry {n} samples at {hz:.0f} Hz in {check_s:g} s, below "
                f"{min_fraction:.0%} of {min(rate_hz, BRIDGE_ODOMETRY_HZ):g} Hz (PX4 bridges it at up to 100 Hz: dds_topics.yaml)", report)
        return report
