"""The DDS link's receive/dispatch core: one Cyclone participant, PX4's topics (px4dds.endpoints.offboard_side),
a WaitSet over the readers, the lock onto one vehicle, timers and wait hooks — the DDS twin of
:class:`~..core.MavlinkCore`.

Samples are taken on the caller's thread (Cyclone's receive threads only fill the reader caches), so the
link stays single-threaded (obligation 1). The vehicle is the first writer seen on each of its topics
(``SampleInfo.publication_handle``); samples of another writer on the same topic — a second vehicle on the
namespace — are counted (``foreign_samples``) and dropped.
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from typing import Callable

from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
from cyclonedds.util import duration

from px4dds.config import open_participant
from px4dds.endpoints import offboard_side

from ..errors import LinkError
from .errors import DdsCounters
from .url import DdsUrl
from .vehicle import DdsVehicleView

READER_DEPTH = {"vehicle_odometry": 16, "vehicle_command_ack": 8}  # others: 2
Handler = Callable[[object, int], None]  # (sample, arrival time.perf_counter_ns())


class DdsCore:
    """Participant, endpoints, dispatch by topic, timers (``due_s``/``run_due`` as the MAVLink core's)."""

    def __init__(self, url: DdsUrl):
        self.url = url
        self.participant = open_participant(url.domain_id, url.network)
        ms = url.message_set
        self.side = offboard_side(self.participant, ms, url.namespace, reader_depth=2, depths=READER_DEPTH)
        self.writers = self.side.writers
        self.stats = DdsCounters()
        self.vehicle = DdsVehicleView()
        self._waitset = WaitSet(self.participant)
        mask = SampleState.NotRead | ViewState.Any | InstanceState.Any
        self._conditions = []
        for reader in self.side.readers.values():
            cond = ReadCondition(reader, mask)
            self._waitset.attach(cond)
            self._conditions.append(cond)
        self._handlers: dict[str, tuple[Handler, ...]] = {}
        self._writer_of: dict[str, int] = {}
        self._timers: tuple = ()
        self._wait_hooks: tuple[Callable[[], None], ...] = ()
        self._lock = threading.RLock()  # the keepalive thread and the caller never take samples at once
        self.closed = False

    # ------------------------------------------------------------------ wiring

    def subscribe(self, key: str, handler: Handler) -> None:
        if key in self.side.readers:
            self._handlers[key] = self._handlers.get(key, ()) + (handler,)

    def add_timer(self, timer) -> None:
        self._timers += (timer,)

    def add_wait_hook(self, hook: Callable[[], None]) -> None:
        self._wait_hooks += (hook,)

    def write(self, key: str, sample) -> None:
        if self.closed:
            raise LinkError(f"{self.url.text}: the link is closed")
        self.writers[key].write(sample)

    # ------------------------------------------------------------------ receiving

    def receive(self) -> int:
        """Take every queued sample and dispatch it; returns how many were dispatched."""
        n = 0
        with self._lock:
            for key, reader in self.side.readers.items():
                samples = reader.take(N=64)
                if not samples:
                    continue
                arrival = time.perf_counter_ns()
                handlers = self._handlers.get(key, ())
                for sample in samples:
                    info = sample.sample_info
                    if not info.valid_data:
                        self.stats.invalid_samples += 1
                        continue
                    writer = self._writer_of.setdefault(key, info.publication_handle)
                    if writer != info.publication_handle:
                        self.stats.foreign_samples += 1
                        continue
                    for handler in handlers:
                        handler(sample, arrival)
                    n += 1
        return n

    def pump(self, timeout_s: float = 0.0) -> None:
        """Wait up to ``timeout_s`` for data (cut short by the next timer), take it, run the timers."""
        now = time.monotonic()
        self.run_timers(now)
        if self.receive():
            self.run_timers(time.monotonic())
            return
        wait = min(timeout_s, max(0.0, self._next_timer_s() - now))
        if wait > 0.0:
            self._waitset.wait(duration(seconds=wait))
        self.receive()
        self.run_timers(time.monotonic())

    def wait_for(self, predicate: Callable[[], bool], timeout_s: float) -> bool:
        """Pump until ``predicate()`` or timeout, running the wait hooks on every turn."""
        deadline = time.monotonic() + timeout_s
        while True:
            if predicate():
                return True
            for hook in self._wait_hooks:
                hook()
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return predicate()
            self.pump(min(remaining, 0.05))

    # ------------------------------------------------------------------ timers

    def _next_timer_s(self) -> float:
        return min((t.due_s for t in self._timers), default=math.inf)

    def run_timers(self, now: float) -> None:
        if not self._lock.acquire(blocking=False):
            return
        try:
            for timer in self._timers:
                if now >= timer.due_s:
                    timer.run_due(now)
        finally:
            self._lock.release()

    @contextlib.contextmanager
    def keepalive(self, period_s: float = 0.02):
        """Run the timers (the held setpoint, the offboard heartbeat) from a helper thread."""
        stop = threading.Event()

        def run():
            while not stop.wait(period_s):
                with contextlib.suppress(LinkError):
                    self.run_timers(time.monotonic())

        thread = threading.Thread(target=run, name="dds-keepalive", daemon=True)
        thread.start()
        try:
            yield
        finally:
            stop.set()
            thread.join()

    def close(self) -> None:
        """Delete the participant (and with it every reader and writer)."""
        if self.closed:
            return
        self.closed = True
        with contextlib.suppress(Exception):
            for cond in self._conditions:
                self._waitset.detach(cond)
        self._conditions = []
        self._waitset = None
        self.side = None  # Cyclone deletes the readers and writers with their last reference
        self.writers = {}
        self.participant = None
        self.side = None  # Cyclone deletes the readers and writers with their last reference
        self.writers = {}
        self.participant = None
