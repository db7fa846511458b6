"""The software-Pixhawk simulation loop: plant ⇄ HIL bridge ⇄ software Pixhawk ⇄ offboard/GCS links.

One thread, one ``select`` loop, no locks. The physics advances one step per HIL exchange (1 ms at
1 kHz); the Pixhawk answers each exchange in-process; streams go out on simulation time.

Pacing (issue 3 §4):

- **real time** (``--realtime``, and in lockstep mode until the first actuator message): physics
  paced to the wall clock, streams due on simulation time after every step.
- **lockstep** (``--lockstep``, the default): every SET_ACTUATOR_CONTROL_TARGET addressed to us
  advances the simulation one control period, then the state streams go out — so a controller that
  answers each state gets a fresh state every period and the run does not depend on the machine's
  speed. The period: the difference of consecutive ``time_usec`` stamps when the sender stamps its
  messages from a control clock (first state's time + k·period; unicontrol's link does) and the
  difference is 1..100 ms; otherwise (stamp 0, a repeated stamp, anything else) the parameter
  SIM_LOCKSTEP_DT (default 5 ms = 200 Hz). Rounded to whole physics steps. Caution: a sender that
  stamps each message with the time of the state it answers only echoes our own period back, so
  whatever period it started with persists — such a sender should stamp 0 and set SIM_LOCKSTEP_DT.
  Messages are taken one at a time at period boundaries, so what a message does happens at a defined
  simulation time. If the next actuator message is later than ``lockstep_wait_s`` (0.5 s of wall
  time) the loop logs it and falls back to real time — a dead offboard process still meets the
  offboard-loss failsafe — and re-enters lockstep with the next actuator message.
- ``frozen_start``: in lockstep mode, hold the world at its first step until the first actuator
  message (streams still go out, paced on the wall clock), so two runs that receive the same message
  sequence are identical to the bit (the real-time prelude otherwise depends on the wall clock).
- a fixed-wing that starts hanging on its propeller (``plant.hanging``: an air start below its trim speed) is
  held in place (``plant.hold``, JSBSim's hold-down) until 0.2 s after the Pixhawk is armed in OFFBOARD
  (``HANG_RELEASE_S``: by then the servos and the motor are where the offboard controller puts them): no autopilot
  mode holds a hang (PX4's Hold is a fixed-wing loiter), so the prelude — streams, arming, the setpoint
  stream, the mode switch — would drop it out of the hang before the offboard controller takes over. This
  stands in for the pilot's hand (or a stand) at the start of a prop-hang; time, motor, servos and sensors
  run as usual meanwhile (the accelerometer reads the hand's reaction to gravity), and a vehicle that never
  enters OFFBOARD stays held. In ``--mode hil`` (PX4's simulator) nothing holds it: the CLI warns.

Speed in lockstep (``pipeline``, ``spin_s``):

- **pipeline** (default on): the streams built from the estimate alone (ODOMETRY, ATTITUDE*,
  LOCAL/GLOBAL_POSITION) of a period's end go out at its *start*, right after the actuator message
  that grants it, when the estimate is already known then: it stands for the truth ``EST_DELAY`` (5 ms)
  earlier, and the truth arrives once per 5 ms exchange (:meth:`plant.pixhawk.telemetry.Telemetry.service_ahead`).
  The offboard computer then computes its next setpoint while the physics steps to that state; the
  messages, their content and the simulation are the same to the bit, only their order within the
  period changes (the estimate streams before the others).
- **spin_s** (default 2 ms): waiting for the next actuator message, poll the links for that long before
  sleeping in ``select`` — waking a sleeping process costs ~50 µs on a virtual machine, twice per period.
  The poll yields the core between tries (``sched_yield``): on a busy machine the runnable processes go
  first, so two simulations side by side on two cores do not starve each other.

Over DDS (``pixhawk.dds``, :mod:`plant.pixhawk.dds`) the DDS face replaces the offboard MAVLink link and grants
periods as SET_ACTUATOR_CONTROL_TARGET does (``pump`` returns the granting sample's stamp). The spin polls its
WaitSet beside the links (``ready``); the sleep waits on the WaitSet, in 10 ms slices while a MAVLink link (a
ground station) is open. A face's ``period_done`` replaces its ``service_streams`` at a period's end.
"""

from __future__ import annotations

import os
import select
import time

from mavio import InProcessLink

_yield = getattr(os, "sched_yield", lambda: None)


class PixhawkLoop:
    HANG_RELEASE_S = 0.2  # a hanging start is let go this long after OFFBOARD: the servos and the motor are then
    # where the offboard controller puts them (the servos slew 50 deg in 0.14 s), not where Hold left them
    def __init__(self, plant, bridge, pixhawk, links, *, lockstep: bool = True, realtime_factor: float = 1.0,
                 lockstep_wait_s: float = 0.5, frozen_start: bool = False, pipeline: bool = True,
                 spin_s: float = 0.002, log=print):
        self.plant, self.bridge, self.px, self.links = plant, bridge, pixhawk, list(links)
        self.face = pixhawk.mavlink  # what the loop needs of a face: handle, streams, keep-alive
        self.dds = getattr(pixhawk, "dds", None)  # the DDS face (pump, ready, wait), or None
        self._faces = (self.face,) if self.dds is None else (self.face, self.dds)
        self._period_done = tuple(getattr(f, "period_done", f.service_streams) for f in self._faces)
        self.lockstep_enabled = lockstep
        self.factor = realtime_factor
        self.wait_s = lockstep_wait_s
        self.frozen_start = frozen_start and lockstep
        self.log = log
        self.pipeline = pipeline
        self.spin_s = spin_s
        self.engaged = False
        self.budget = 0
        self.step_us = 0
        self.period_us = 0
        self._waiting_since: float | None = None  # wall time the engaged loop started waiting for a grant
        self._last_stamp_us = None
        self.fallbacks = 0
        self.lockstep_periods = 0
        self._ever_engaged = False
        self._rt_wall0 = self._rt_sim0 = 0.0
        self._fds = [l.fileno() for l in self.links if l.fileno() is not None]
        self._poller = select.poll()
        for fd in self._fds:
            self._poller.register(fd, select.POLLIN)
        self._held = bool(getattr(plant, "hanging", False)) and hasattr(plant, "hold")
        self._release_at_us = None
        if self._held:
            plant.hold(True)
            log("hanging on the propeller: held in place until OFFBOARD")
        self.step()  # one exchange: the pixhawk has sensors and an estimate from the start
        self._rebase()

    # ------------------------------------------------------------ stepping
    def step(self) -> None:
        if self._held:
            self._hold_step()
        t0 = self.plant.time_us
        self.bridge.exchange()
        if not self.step_us:
            self.step_us = max(1, self.plant.time_us - t0)

    def _hold_step(self) -> None:
        """A hanging start: let go ``HANG_RELEASE_S`` after the Pixhawk is armed in OFFBOARD (module docstring)."""
        commander = self.px.commander
        if not (commander.armed and commander.mode == "OFFBOARD"):  # flown, not only selected (a failsafe)
            self._release_at_us = None
            return
        now = self.plant.time_us
        if self._release_at_us is None:
            self._release_at_us = now + int(self.HANG_RELEASE_S * 1e6)
        elif now >= self._release_at_us:
            self._held = False
            self.plant.hold(False)
            self.log(f"released from the hang at t={now / 1e6:.3f} s, {self.HANG_RELEASE_S:g} s into OFFBOARD")

    def _rebase(self) -> None:
        self._rt_wall0, self._rt_sim0 = time.monotonic(), self.plant.time_us

    @property
    def mode(self) -> str:
        if self.engaged:
            return "LOCKSTEP"
        return "FROZEN" if self.frozen_start and not self._ever_engaged else "REALTIME"

    # ------------------------------------------------------------- inbound
    def _pump(self) -> bool:
        """Handle queued messages until one advances time; True if one did (and lockstep applies)."""
        for link in self.links:
            while True:
                msg = link.next_message()
                if msg is None:
                    break
                if self.face.handle(msg, link) and self.lockstep_enabled:
                    self._grant(int(msg.time_usec))
                    return True
        if self.dds is not None:
            stamp = self.dds.pump(self.lockstep_enabled)
            if stamp is not None and self.lockstep_enabled:
                self._grant(stamp)
                return True
        return False

    def _grant(self, stamp: int) -> None:
        """An actuator message stamped ``stamp`` (µs of its sender's control clock; 0: none) grants a period."""
        period = 0
        if self._last_stamp_us is not None and stamp > self._last_stamp_us:
            delta = stamp - self._last_stamp_us
            if 1000 <= delta <= 100_000:
                period = delta
        self._last_stamp_us = stamp if stamp > 0 else None
        if not period:
            period = int(round(self.px.params["SIM_LOCKSTEP_DT"] * 1000))
        steps = max(1, int(round(period / self.step_us)))
        if not self.engaged:
            if self.frozen_start and not self._ever_engaged:
                for face in self._faces:
                    face.reset_stream_schedule()
            self.engaged = self._ever_engaged = True
            self.log(f"lockstep: engaged at t={self.plant.time_us / 1e6:.3f} s, "
                     f"{steps * self.step_us / 1000:.1f} ms per actuator message")
        self.period_us = steps * self.step_us
        self.budget += steps
        if self.pipeline and self.budget == steps:
            t = self.plant.time_us
            for face in self._faces:
                face.service_streams_ahead(t + steps * self.step_us, t + self.step_us)

    def _wait(self, timeout: float, spin: bool = False) -> None:
        """Sleep until a link (or the DDS face) has input or ``timeout``; with ``spin``, poll for up to ``spin_s``
        first."""
        dds, fds = self.dds, self._fds
        if spin and self.spin_s > 0 and timeout > 0 and (fds or dds is not None):
            poll, clock, pause = self._poller.poll, time.perf_counter, _yield
            ready = dds.ready if dds is not None else None
            end = clock() + min(timeout, self.spin_s)
            while clock() < end:
                if (fds and poll(0)) or (ready is not None and ready()):
                    return
                pause()  # a busy machine: let the runnable processes (the peer) go first
            timeout -= self.spin_s
        if timeout <= 0:
            return
        if dds is not None:
            dds.wait(min(timeout, 0.01) if fds else timeout)  # Cyclone cannot wait on a file descriptor
        elif fds:
            select.select(fds, [], [], timeout)
        else:
            time.sleep(timeout)

    # ---------------------------------------------------------------- loop
    def run(self, should_stop, max_sim_s: float | None = None, status=None, status_every_s: float = 1.0) -> None:
        """Run until ``should_stop()`` is true (or ``max_sim_s`` of simulation time has passed)."""
        end_us = None if max_sim_s is None else self.plant.time_us + int(max_sim_s * 1e6)
        next_status = time.monotonic() + status_every_s
        self._waiting_since = None
        faces, period_done = self._faces, self._period_done
        while not should_stop():
            if end_us is not None and self.plant.time_us >= end_us:
                break
            if self.engaged and self.budget > 0:  # the granted period, one physics step per turn
                self.step()
                self.budget -= 1
                if self.budget == 0:
                    self.lockstep_periods += 1
                    for done in period_done:
                        done()
                continue
            wall = time.monotonic()
            if status is not None and wall >= next_status:
                next_status = wall + status_every_s
                status(self)
            for face in faces:
                face.keep_alive(wall)
            if self.engaged:
                self._await_grant()
                continue
            if self.frozen_start and not self._ever_engaged:
                self._frozen_tick()
                continue
            self._realtime_tick()

    def _await_grant(self) -> None:
        """Lockstep, the period done: take the next message, or wait for one; fall back to real time when no
        actuator message came for ``lockstep_wait_s``."""
        if self._pump():
            self._waiting_since = None
            return
        now = time.monotonic()
        if self._waiting_since is None:
            self._waiting_since = now
        waited = now - self._waiting_since
        if waited > self.wait_s:
            self.fallbacks += 1
            self.engaged = False
            self._waiting_since = None
            self.log(f"lockstep: no actuator message for {self.wait_s:.2f} s at "
                     f"t={self.plant.time_us / 1e6:.3f} s; running in real time")
            self._rebase()
            return
        self._wait(min(0.1, self.wait_s - waited), spin=True)  # stay responsive to stop

    def _realtime_tick(self) -> None:
        target = self._rt_sim0 + (time.monotonic() - self._rt_wall0) * 1e6 * self.factor
        n = 0
        while self.plant.time_us + self.step_us <= target and n < 50:
            self.step()
            for face in self._faces:
                face.service_streams()
            n += 1
        if target - self.plant.time_us > 200_000:  # machine too slow for real time: do not spiral
            self._rebase()
        if self._pump():
            return  # lockstep engaged: the period is stepped at once
        lag_us = self.plant.time_us + self.step_us - target
        self._wait(max(0.0, lag_us * 1e-6 / self.factor))

    def _frozen_tick(self) -> None:
        schedule = self._rt_sim0 + int((time.monotonic() - self._rt_wall0) * 1e6)
        for face in self._faces:
            face.service_streams(schedule_us=schedule)
        if not self._pump():
            self._wait(0.002)


def build_software_pixhawk(plant, cfg, *, mavlink_url: str | None = "udpout:127.0.0.1:14540",
                           gcs_url: str | None = "udpout:127.0.0.1:14550", lockstep: bool = True,
                           realtime_factor: float = 1.0, params: dict | None = None, frozen_start: bool = False,
                           lockstep_wait_s: float = 0.5, system_id: int = 1, log=print,
                           exchange_steps: int = 1, pipeline: bool = True, spin_s: float = 0.002,
                           dds=None) -> PixhawkLoop:
    """Wire plant → HilBridge (``exchange_steps`` physics steps per exchange) → SoftwarePixhawk → MAVLink links
    (and, with ``dds`` a :class:`plant.pixhawk.dds.face.DdsConfig`, the DDS face instead of the offboard MAVLink link).

    The software Pixhawk's estimate is truth + error, so it needs no IMU at the physics rate: the CLI
    exchanges once per control period (5 physics steps at 1 kHz), which removes most of the per-step
    message cost. A lockstep period must then be a whole number of exchanges."""
    from plant.hil.bridge import HilBridge
    from mavio import Endpoint
    from plant.pixhawk.vehicle import SoftwarePixhawk
    from plant.pixhawk.airframe import from_model
    from plant.pixhawk.streams import GCS_DEFAULT_HZ, ONBOARD_DEFAULT_HZ

    from plant.pixhawk.params import sensor_mirrors
    af = from_model(plant.info)  # the autopilot's own figures, from the plant's JSBSim model
    # the plant's sensor knobs as read-only parameters (plant/sensors/models.py)
    params = {**sensor_mirrors(plant.sensor_config), **(params or {})}
    bridge_end, px_end = InProcessLink.pair()
    bridge = HilBridge(plant, bridge_end, steps_per_exchange=exchange_steps, log=log)
    px = SoftwarePixhawk(airframe=af, output_names=plant.output_names, hil_link=px_end,
                         home=(cfg.home_lat_deg, cfg.home_lon_deg, cfg.home_alt_m),
                         in_air=str(cfg.initial).startswith("air"), seed=cfg.seed, params=params,
                         sensor_noise=cfg.sensor_noise, system_id=system_id, log=log, dds=dds)
    if dds is not None:
        mavlink_url = None  # the offboard process speaks DDS; a ground station may stay on MAVLink
    links = []
    for name, url, rates in (("offboard", mavlink_url, ONBOARD_DEFAULT_HZ), ("gcs", gcs_url, GCS_DEFAULT_HZ)):
        if url:
            link = Endpoint.open(url, system_id, px.compid)
            px.add_link(name, link, rates)
            links.append(link)
    return PixhawkLoop(plant, bridge, px, links, lockstep=lockstep, realtime_factor=realtime_factor,
                       lockstep_wait_s=lockstep_wait_s, frozen_start=frozen_start, pipeline=pipeline,
                       spin_s=spin_s, log=log)
