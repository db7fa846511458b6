"""Conformance checks for any :class:`~unicontrol_offboard.link.interface.VehicleLink` (the MAVLink session
today, the DDS link next): the same checks, through the interface only, against a real vehicle.

The vehicle is the software Pixhawk (``python -m plant``, quadrotor on the ground, lockstep), whatever the
link speaks; ``Conformance.open_link()`` makes a fresh, unconnected link to it (called once per scenario:
the second one must find the vehicle again). Each check raises AssertionError saying which obligation of
the interface's docstring it broke (the numbers are its list's).

    c = Conformance(open_link=..., open_silent_link=..., n_controls=4)
    c.check_no_vehicle(); facts = c.check_life_cycle(); c.check_offboard_loss()
    c.check_vehicle_counters(plant_stats, facts)
"""

from __future__ import annotations

import inspect
import math
import time
from dataclasses import dataclass
from typing import Callable

from unicontrol_offboard.link.errors import VehicleTimeout
from unicontrol_offboard.link.interface import LinkCounters, StateEvent, VehicleLink, VehicleText

NAN = float("nan")
# the call forms the runner uses: each must bind to the implementation's signature
CALLS = {
    "connect": ((), {"timeout_s": 1.0}), "request_streams": ((), {"rate_hz": 200.0}),
    "hold_setpoint": (([0.0], ), {"rate_hz": 20.0}), "arm": ((), {}), "disarm": ((), {}),
    "start_offboard": (([0.0],), {"rate_hz": 20.0, "wall_clock": False}), "leave_offboard": ((), {}),
    "wait_state": ((), {"timeout_s": 0.1}), "send_actuators": (([0.0],), {}), "pump": ((0.05,), {}),
    "keepalive": ((), {}), "close": ((), {}),
}


@dataclass
class Conformance:
    open_link: Callable[[], VehicleLink]  # a fresh link to the vehicle under test, not connected
    open_silent_link: Callable[[], VehicleLink]  # a link to where no vehicle is
    n_controls: int  # the airframe's outputs
    rate_hz: float = 200.0
    lockstep: bool = True  # the vehicle steps once per setpoint (so not answering is a state gap)
    hold_hz: float = 2.5  # the runner's held-setpoint rate in lockstep
    connect_timeout_s: float = 20.0

    # ------------------------------------------------------------------ the shape

    def check_shape(self, link: VehicleLink) -> None:
        assert isinstance(link, VehicleLink), f"{type(link).__name__} lacks members of VehicleLink"
        for name, (args, kwargs) in CALLS.items():
            inspect.signature(getattr(link, name)).bind(*args, **kwargs)  # TypeError if a call form is refused
        assert link.max_controls >= self.n_controls and link.prestream_s > 0.0
        assert isinstance(link.url, str) and isinstance(link.opened_s, float)
        for name in LinkCounters.__annotations__:
            assert isinstance(getattr(link.stats, name), int), f"counter {name} (11)"
        assert set(LinkCounters.__annotations__) <= set(link.stats.as_dict())

    def check_no_vehicle(self) -> None:
        """2: nothing there → VehicleTimeout naming where it listened; close is idempotent."""
        link = self.open_silent_link()
        try:
            t0 = time.monotonic()
            try:
                link.connect(timeout_s=0.3)
            except VehicleTimeout as exc:
                assert link.url in str(exc), f"VehicleTimeout must name {link.url}: {exc}"
            else:
                raise AssertionError("connect to nothing returned (2)")
            assert time.monotonic() - t0 < 5.0
        finally:
            link.close()
            link.close()
        assert link.closed

    # ------------------------------------------------------------------ scenario 1: a flight, close → Hold

    def _arm_and_enter_offboard(self, link: VehicleLink, idle: list) -> None:
        view = link.connect(timeout_s=self.connect_timeout_s)
        assert view is link.vehicle and not view.armed and not view.offboard, str(view)
        assert isinstance(view.mode, str) and isinstance(view.on_ground, bool)
        assert isinstance(view.landed_state_known, bool)
        assert isinstance(link.request_streams(rate_hz=self.rate_hz), dict)
        link.hold_setpoint(idle, rate_hz=self.hold_hz)
        link.arm()
        assert link.vehicle.armed and not link.vehicle.offboard, "arm (1)"
        before = self._states(link, 1)[0]
        n0 = link.stats.actuator_msgs
        link.start_offboard(idle, rate_hz=self.hold_hz, wall_clock=not self.lockstep)
        assert link.vehicle.offboard and link.vehicle.mode == "OFFBOARD", f"start_offboard (7): {link.vehicle}"
        assert link.stats.actuator_msgs - n0 >= 2, "start_offboard streams before it switches (7)"
        link.hold_setpoint(None)
        after = self._states(link, 1)[0]
        assert after.time_us - before.time_us >= link.prestream_s * 1e6, "prestream shorter than prestream_s (7)"

    def _states(self, link: VehicleLink, n: int, answer: list | None = None) -> list[StateEvent]:
        events = []
        for _ in range(n):
            ev = link.wait_state(timeout_s=2.0)
            assert isinstance(ev, StateEvent), "state stream stopped (4)"
            s = ev.state
            assert all(math.isfinite(x) for x in (*s.p_i, *s.v_b, *s.q, *s.omega_b)), s
            assert abs(math.hypot(*s.q) - 1.0) < 1e-6, "q is a unit quaternion (4)"
            assert abs(ev.time_us - s.time_s * 1e6) <= 1.0, "time_us is the state's vehicle time (4)"
            if answer is not None:
                sent_ns = link.send_actuators(answer)
                assert isinstance(sent_ns, int) and sent_ns > ev.arrival_ns, "send_actuators returns when it sent (5)"
            events.append(ev)
        arrivals = [e.arrival_ns for e in events]
        assert arrivals == sorted(arrivals) and len(set(e.seq for e in events)) == n
        assert all(b.time_us >= a.time_us for a, b in zip(events, events[1:])), "vehicle time goes back (4)"
        return events

    def check_life_cycle(self, steps: int = 40) -> dict:
        """1, 3-7, 9-11: connect, streams, arm, offboard behind a stream, a flight of ``steps`` answered
        states (NaN and out-of-range values replaced and counted), close → Hold and disarmed on the ground."""
        idle = [0.0] * self.n_controls
        link = self.open_link()
        self.check_shape(link)
        texts = []
        link.on_statustext = texts.append
        with link:
            self._arm_and_enter_offboard(link, idle)
            flown = self._states(link, steps, answer=idle)
            if self.lockstep:
                assert all(b.time_us > a.time_us for a, b in zip(flown, flown[1:])), "a new state per setpoint (4)"
            bad0, clip0 = link.stats.controls_nonfinite, link.stats.controls_clipped
            self._states(link, 1, answer=[NAN] * self.n_controls)
            self._states(link, 1, answer=[1.5] + idle[1:])
            assert link.stats.controls_nonfinite - bad0 == self.n_controls, "NaN replaced and counted (5)"
            assert link.stats.controls_clipped - clip0 == 1, "out of range clipped and counted (5)"
            self._states(link, 3, answer=idle)
            assert link.vehicle.offboard and link.vehicle.armed and link.vehicle.on_ground, str(link.vehicle)
        assert link.closed and link.close_errors == [], link.close_errors
        assert link.vehicle.mode == "AUTO.LOITER" and not link.vehicle.armed, f"close → Hold, disarmed (9): {link.vehicle}"
        link.close()  # idempotent
        assert all(isinstance(t, VehicleText) for t in link.vehicle_texts) and list(link.vehicle_texts) == texts[-100:]
        stats = link.stats.as_dict()
        assert stats["states"] >= steps + 5 and stats["actuator_msgs"] >= steps + 5, stats
        return {"steps": steps + 5, "stats": stats}

    # ------------------------------------------------------------------ scenario 2: the vehicle takes over

    def check_offboard_loss(self, steps: int = 10, takeover_timeout_s: float = 10.0) -> None:
        """4 and 8: not answering a lockstep vehicle is a state gap (wait_state → None); the vehicle's
        offboard-loss failsafe takes over, the view says so, and the link sends nothing of its own meanwhile
        (a stream that came back would hand the vehicle back to OFFBOARD); close disarms it on the ground."""
        idle = [0.0] * self.n_controls
        link = self.open_link()
        with link:
            self._arm_and_enter_offboard(link, idle)
            self._states(link, steps, answer=idle)
            n_sent = link.stats.actuator_msgs
            if self.lockstep:
                gaps = [link.wait_state(timeout_s=0.1) for _ in range(3)]
                assert None in gaps, "no state gap while nobody answers a lockstep vehicle (4)"
            deadline = time.monotonic() + takeover_timeout_s
            while link.vehicle.offboard and time.monotonic() < deadline:
                link.pump(0.05)
            assert not link.vehicle.offboard, f"the vehicle's failsafe never showed (8): {link.vehicle}"
            assert link.stats.actuator_msgs == n_sent, "the link sent setpoints nobody asked for (8)"
            link.wait_state(timeout_s=1.0)
            assert link.stats.actuator_msgs == n_sent
        assert link.close_errors == [] and not link.vehicle.armed and not link.vehicle.offboard, str(link.vehicle)

    # ------------------------------------------------------------------ what the vehicle saw

    @staticmethod
    def check_vehicle_counters(vehicle_stats: dict, facts: dict) -> None:
        """5: the software Pixhawk's own counters — every answered state applied, no NaN ever arrived."""
        assert vehicle_stats.get("rejected_nan") == 0, vehicle_stats
        assert vehicle_stats.get("setpoints_applied", 0) >= facts["steps"], vehicle_stats
