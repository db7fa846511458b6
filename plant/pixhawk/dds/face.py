"""The software Pixhawk's DDS face: PX4 v1.15+'s ``uxrce_dds_client`` (+ the Micro XRCE-DDS Agent) as the offboard
process sees it on a Cyclone DDS domain — px4dds' topics, types and QoS (``px4dds.endpoints.px4_side``), the
loopback configuration of ``px4dds.config`` unless an interface is named — translated to calls on the vehicle's
parts, as the MAVLink face does (:mod:`plant.pixhawk.mavlink_face`).

In: VehicleCommand (:mod:`.commands`), OffboardControlMode and the setpoints (:mod:`.intake`). Out:
VehicleOdometry, VehicleStatus, VehicleControlMode, VehicleLandDetected (:mod:`.telemetry`), VehicleCommandAck.

**Order.** DDS keeps no order across topics; the offboard process writes a step's samples in an order
(OffboardControlMode, ActuatorServos, ActuatorMotors, …) and Cyclone delivers one writer process's samples in
the order they were sent. :meth:`DdsFace.pump` takes what every reader holds, sorts it by the writers'
``source_timestamp`` and handles it in that order until a sample grants a lockstep period (:mod:`.intake`),
keeping the rest for after the period — so what a sample does happens at a defined vehicle time, and a seed
reproduces a flight, as with MAVLink's single stream.

**Waiting** (:mod:`plant.pixhawk.runner`): a Cyclone WaitSet with a ReadCondition on every reader;
:meth:`ready` (non-blocking, ~2 µs) for the runner's spin, :meth:`wait` to sleep until a sample arrives.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet

import px4dds.types.fastcdr  # noqa: F401  (fast decoders for the fmu/in samples read every period)
from px4dds.config import LOOPBACK, DdsNetwork, open_participant
from px4dds.endpoints import px4_side
from px4dds.topics import check_namespace, set_topic_names
from px4dds.types.sets import MessageSet

from plant.pixhawk.commander import StatusChanged
from plant.pixhawk.dds.commands import DdsCommands
from plant.pixhawk.dds.intake import DdsIntake
from plant.pixhawk.dds.stats import DdsStats
from plant.pixhawk.dds.telemetry import DdsTelemetry

# handling order of samples with the same source timestamp (a step's commands and mode before its setpoints)
PRIORITY = {"vehicle_command": 0, "offboard_control_mode": 1, "actuator_servos": 2, "vehicle_thrust_setpoint": 3,
            "actuator_motors": 4, "vehicle_torque_setpoint": 5}
READER_DEPTH = 16  # a lost ActuatorMotors would be a lost lockstep period: keep a few (PX4: 2 x the uORB queue)
_ANY = SampleState.Any | ViewState.Any | InstanceState.Any


@dataclass(frozen=True)
class DdsConfig:
    """Where the face lives: the PX4 message set it speaks, DDS domain, namespace (``uav_N``) and network
    (``interface`` None: loopback only; ``peers``: unicast discovery addresses)."""

    message_set: MessageSet
    domain: int = 0
    namespace: str | None = None
    interface: str | None = None
    peers: tuple[str, ...] = field(default=(LOOPBACK,))

    def topic_names(self) -> dict[str, str]:
        return set_topic_names(self.message_set, check_namespace(self.namespace))


class DdsFace:
    """The vehicle's parts it speaks for: ``commander``, ``flight`` (clock, setpoint, outputs, landed),
    ``estimator``, ``params``; ``airframe`` and ``output_names`` (the output mapping, the allocator); ``resets()``:
    estimator resets for VehicleOdometry.reset_counter."""

    def __init__(self, config: DdsConfig, *, airframe, output_names, commander, flight, estimator, params,
                 system_id: int, resets, log=print):
        self.config, self.stats = config, DdsStats()
        self._commander, self._flight, self._log = commander, flight, log
        net = DdsNetwork(interface=config.interface, peers=tuple(config.peers) or (LOOPBACK,))
        self.participant = open_participant(config.domain, net)
        ms = config.message_set
        self.side = px4_side(self.participant, ms, check_namespace(config.namespace), reader_depth=READER_DEPTH)
        self.intake = DdsIntake(airframe=airframe, output_names=output_names, commander=commander, flight=flight,
                                params=params, stats=self.stats, on_level_change=self._level_changed)
        self.telemetry = DdsTelemetry(self.side, commander=commander, flight=flight, estimator=estimator,
                                      stats=self.stats, rotary_wing=airframe.kind == "multicopter",
                                      system_type=airframe.mav_type, system_id=system_id, resets=resets,
                                      offboard_kind=lambda: self.intake.kind)
        ack_writer = self.side.writers.get("vehicle_command_ack")
        self._ack_w, self._ack_cls = ack_writer, ms.idl("vehicle_command_ack") if ack_writer else None
        self.commands = DdsCommands(commander=commander, clock=flight, ack=self._ack, stats=self.stats,
                                    system_id=system_id, log=log)
        self._handlers = {"vehicle_command": self._command, "offboard_control_mode": self.intake.offboard_mode,
                          "actuator_servos": self.intake.servos, "vehicle_thrust_setpoint": self.intake.thrust,
                          "actuator_motors": self._motors, "vehicle_torque_setpoint": self._torque}
        self._readers = [(k, r, PRIORITY.get(k, 9)) for k, r in self.side.readers.items()]
        self._waitset = WaitSet(self.participant)
        self._conditions = [ReadCondition(r, _ANY) for _, r, _ in self._readers]
        for cond in self._conditions:
            self._waitset.attach(cond)
        self._queue: deque = deque()
        self._offboard = commander.mode == "OFFBOARD"
        commander.subscribe(self._on_commander)

    # ------------------------------------------------------------ in
    def ready(self) -> bool:
        """A sample waits to be handled (non-blocking)."""
        return bool(self._queue) or self._waitset.wait(0) > 0

    def wait(self, timeout_s: float) -> bool:
        """Sleep until a sample arrives or ``timeout_s`` passes."""
        return bool(self._queue) or self._waitset.wait(max(0, int(timeout_s * 1e9))) > 0

    def pump(self, stop_at_grant: bool = True) -> int | None:
        """Handle the samples that arrived, in the order they were written, up to the first that grants a lockstep
        period; return its control-clock stamp (µs; 0 if unstamped), None if none did."""
        if self._waitset.wait(0) > 0:
            self._collect()
        queue, handlers = self._queue, self._handlers
        stamp = None
        while queue:
            _, _, key, sample = queue.popleft()
            if not sample.sample_info.valid_data:
                self.stats.invalid_samples += 1
                continue
            granted = handlers[key](sample)
            if granted is not None:
                self.stats.grants += 1
                stamp = granted
                if stop_at_grant:
                    return stamp
        return stamp

    def _collect(self) -> None:
        items = list(self._queue)
        for key, reader, prio in self._readers:
            for s in reader.take(N=64):
                items.append((s.sample_info.source_timestamp, prio, key, s))
        items.sort(key=lambda it: (it[0], it[1]))
        self._queue = deque(items)

    def _command(self, cmd):
        self.commands.handle(cmd)

    def _motors(self, s):
        return int(s.timestamp) if self.intake.motors(s) else None

    def _torque(self, s):
        return int(s.timestamp) if self.intake.torque(s) else None

    def _ack(self, command: int, result: int, source_system: int, source_component: int) -> None:
        if self._ack_w is None:
            return
        self._ack_w.write(self._ack_cls(timestamp=self._flight.now_us, command=command, result=result,
                                        target_system=source_system, target_component=source_component))
        self.stats.acks_out += 1

    # ------------------------------------------------------------ events
    def _on_commander(self, event) -> None:
        if type(event) is not StatusChanged:
            return
        c = self._commander
        self.telemetry.on_arming(c.armed, self._flight.now_us)
        offboard = c.mode == "OFFBOARD"
        if offboard and not self._offboard:
            self.intake.entered_offboard()
        self._offboard = offboard
        self.telemetry.status()

    def _level_changed(self) -> None:
        if self._commander.mode == "OFFBOARD":
            self.telemetry.status()

    # ------------------------------------------- the lockstep runner's view
    def service_streams(self, schedule_us: int | None = None) -> None:
        self.telemetry.service(schedule_us)

    def service_streams_ahead(self, at_us: int, next_sample_us: int) -> bool:
        return self.telemetry.odometry_ahead(at_us, next_sample_us)

    def period_done(self) -> None:
        self.telemetry.period_done()

    def reset_stream_schedule(self) -> None:
        self.telemetry.reset_schedule()

    def keep_alive(self, wall_s: float) -> None:
        self.telemetry.keep_alive(wall_s)

    def describe(self) -> dict:
        """What the READY line says about it."""
        c = self.config
        return {"dds_domain": c.domain, "dds_namespace": check_namespace(c.namespace) or "none",
                "px4": c.message_set.name, "dds_iface": c.interface or LOOPBACK}
