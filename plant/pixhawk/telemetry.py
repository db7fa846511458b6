"""The software Pixhawk's MAVLink telemetry: the streams of each link (PX4: one mavlink instance per link), sent
when due on simulation time, and the messages sent at once (HEARTBEAT on a status change, REQUEST_MESSAGE).

The messages are built by :mod:`plant.pixhawk.streams` from a :class:`StreamSource` — read-only references to
the parts they describe — and the estimate (:class:`plant.pixhawk.estimator.Estimator`), asked for at most once
per call and only when a message due needs it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from plant.pixhawk import streams


@dataclass(frozen=True)
class StreamSource:
    """What the stream builders read: ``commander`` (mode, arming), ``flight`` (outputs, throttle, landed),
    ``sensors`` (the last HIL_SENSOR and HIL_GPS: ``imu``, ``gps``), ``estimator`` (ready, cfg), ``params``,
    ``home`` (the local origin: ``lat0``, ``lon0``, ``alt0``), ``stats`` (``bad_frames_total()``), and the
    vehicle's MAV_TYPE and system id."""

    mav_type: int
    sysid: int
    commander: object
    flight: object
    sensors: object
    estimator: object
    params: object
    home: object
    stats: object


class Telemetry:
    """The links and their stream schedules (:class:`plant.pixhawk.streams.StreamSet`)."""

    def __init__(self, source: StreamSource, clock):
        """``clock.now_us``: the vehicle's time (the flight stack's)."""
        self._src, self._clock, self._estimator = source, clock, source.estimator
        self._links: dict[str, object] = {}
        self._stream_sets: dict[str, streams.StreamSet] = {}
        self._last_heartbeat_wall = time.monotonic()

    @property
    def links(self) -> dict:
        """Name -> link (``offboard``, ``gcs``), in the order they were added."""
        return self._links

    @property
    def stream_sets(self) -> dict:
        """Name -> the link's :class:`plant.pixhawk.streams.StreamSet`."""
        return self._stream_sets

    def add_link(self, name: str, link, default_hz: dict) -> None:
        self._links[name] = link
        self._stream_sets[name] = streams.StreamSet(default_hz)

    def stream_set(self, link):
        """The stream schedule of ``link``, None if it is not one of ours."""
        for name, candidate in self._links.items():
            if candidate is link:
                return self._stream_sets[name]
        return None

    def send_all(self, msg) -> None:
        for link in self._links.values():
            link.send(msg)

    def heartbeat_now(self) -> None:
        """An extra HEARTBEAT on every link (status changes; wall-clock keep-alive in lockstep)."""
        self.send_all(streams.b_heartbeat(self._src, self._clock.now_us, None))
        self._last_heartbeat_wall = time.monotonic()

    def keep_alive(self, wall_s: float) -> None:
        """A HEARTBEAT if none went out for 1 s of wall time: simulation time may crawl (lockstep with a slow
        sender, a frozen start), and peers such as MAVSDK time out after a few seconds without one."""
        if wall_s - self._last_heartbeat_wall > 1.0:
            self.heartbeat_now()

    def service(self, schedule_us: int | None = None) -> None:
        """Send every stream message that is due on each link. Due times are simulation time, unless
        ``schedule_us`` gives another clock (the frozen start streams the frozen state on wall time)."""
        est = None
        now = self._clock.now_us
        clock = now if schedule_us is None else schedule_us
        builders, needs_estimate, src = streams.BUILDERS, streams.NEEDS_ESTIMATE, self._src
        for name, link in self._links.items():
            for msg_id in self._stream_sets[name].due(clock):
                if est is None and msg_id in needs_estimate:
                    est = self._estimator.estimate(now)
                    if est is None:
                        continue
                msg = builders[msg_id](src, now, est)
                if msg is not None:
                    link.send(msg)
                    if msg_id == streams.HEARTBEAT:
                        self._last_heartbeat_wall = time.monotonic()

    def service_ahead(self, at_us: int, next_sample_us: int) -> bool:
        """Send now the streams due at ``at_us`` (a later simulation time) that are built from the estimate alone
        (``streams.FROM_ESTIMATE``: ODOMETRY, ATTITUDE*, LOCAL/GLOBAL_POSITION), if the estimate at ``at_us`` is
        already known (:meth:`Estimator.predictable`: no truth sample before ``next_sample_us`` is still to
        come). They carry exactly what :meth:`service` at ``at_us`` would send; that call then sends the rest.
        The lockstep loop uses it at the start of a period, so that the offboard computer works on the next
        state while the physics steps to it. Returns whether it could."""
        if not self._estimator.predictable(at_us, next_sample_us):
            return False
        est = None
        builders, src = streams.BUILDERS, self._src
        for name, link in self._links.items():
            for msg_id in self._stream_sets[name].due(at_us, streams.FROM_ESTIMATE):
                if est is None:
                    est = self._estimator.estimate(at_us)
                link.send(builders[msg_id](src, at_us, est))
        return True

    def reset_schedule(self) -> None:
        """Every stream due now (a restart of the schedules)."""
        for ss in self._stream_sets.values():
            ss.reset(self._clock.now_us)

    def send_now(self, msg_id: int, link) -> bool:
        """One message on ``link`` now (REQUEST_MESSAGE); False if it needs an estimate and there is none."""
        now = self._clock.now_us
        est = self._estimator.estimate(now)
        if msg_id in streams.NEEDS_ESTIMATE and est is None:
            return False
        msg = streams.BUILDERS[msg_id](self._src, now, est)
        if msg is not None:
            link.send(msg)
        return msg is not None
