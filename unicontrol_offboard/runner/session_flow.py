"""One flight from start to end: open the link (starting the embedded SIL plant if no vehicle is given),
connect, request streams, arm, enter OFFBOARD, fly, leave OFFBOARD, and write log, report and plots —
whatever happens in between (failsafe, Ctrl-C), the logs are flushed and closed."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..airframe import Airframe
from ..link.errors import LinkError, VehicleTimeout
from ..link.factory import open_vehicle_link
from ..missions.loader import Mission
from .csvlog import FlightLog
from .flight import FlightAborted, FlightResult, StatusLine, fly_mission, interrupt_exit
from .preflight import NotConfirmed, StartConditionError, check_start_condition, confirm_arming, gain_warnings
from .report import build_report, summary_table, write_report
from .sil import SilPlant
from .step import safe_output

WARNING = 4  # MAV_SEVERITY_WARNING: vehicle STATUSTEXTs this severe or worse are printed while flying


@dataclass
class FlightSetup:
    mission: Mission
    airframe: Airframe
    connect: str | None = None
    yes: bool = False
    log_dir: Path = Path("runs")
    report_path: Path | None = None
    plot: bool = False
    realtime: bool = False
    seed: int = 1
    wind: str = "none"
    plant_set: dict = field(default_factory=dict)
    rate_hz: float = 200.0
    timeout_s: float = 20.0
    quiet: bool = False
    gain_overrides: list = field(default_factory=list)  # the --gain items, already applied to ``mission``
    output: str = "actuators"  # over DDS: "actuators" (direct_actuator) or "wrench" (thrust_and_torque)


class SilPlantExited(RuntimeError):
    """The embedded plant exited before the link came up (exit status 2: it refused its options)."""

    def __init__(self, returncode: int | None, output: str):
        self.returncode, self.output = returncode, output.strip()
        super().__init__(f"the SIL plant exited (status {returncode})" + (f": {self.output}" if self.output else ""))


def _connect(link, plant: SilPlant | None, timeout_s: float):
    """Wait for the vehicle's HEARTBEAT; with the embedded plant, stop waiting as soon as it has exited (e.g.
    a bad --wind or --plant-set, which it refuses at once with exit status 2)."""
    if plant is None:
        return link.connect(timeout_s=timeout_s)
    deadline = time.monotonic() + timeout_s
    while True:
        remaining = deadline - time.monotonic()
        try:
            return link.connect(timeout_s=max(0.0, min(0.2, remaining)))
        except VehicleTimeout:
            if not plant.alive():
                raise SilPlantExited(plant.proc.returncode, plant.output_tail()) from None
            if remaining <= 0.2:
                raise VehicleTimeout(link.url, timeout_s, "the SIL plant runs but sends nothing") from None


def execute(setup: FlightSetup) -> int:
    """Fly ``setup`` from start to end and write its log, report and plots whatever happens in between. Exit
    status: 0 the criteria passed, 1 they did not or the flight stopped early, 2 bad input (nothing armed),
    130 / 143 interrupted by SIGINT / SIGTERM."""
    run = FlightRun(setup)
    exit_code = 1
    try:
        run.open_link()
        run.connect()
        run.enter_offboard()
        run.fly()
    except KeyboardInterrupt as exc:
        exit_code = run.interrupted(exc)
    except NotConfirmed:
        run.stopped("not confirmed", "not confirmed: not arming")
    except StartConditionError as exc:
        exit_code = run.refused(exc, 2)  # the mission cannot be flown from where the vehicle is: nothing armed
    except SilPlantExited as exc:
        exit_code = run.refused(exc, 2 if exc.returncode == 2 else 1)  # 2: it refused --wind, --plant-set, [sil]
    except LinkError as exc:
        run.stopped(f"link: {exc}", f"unicontrol: {exc}")
        if run.plant is not None and not run.plant.alive():
            run.status.event("the SIL plant exited:\n" + run.plant.output_tail())
    finally:
        run.close()
    report = run.write_outputs()
    if exit_code in (2, 130, 143):
        return exit_code
    return 0 if report["passed"] else 1


def _link_name(setup: FlightSetup) -> str:
    if setup.connect is not None:
        return setup.connect
    return "embedded SIL (real time)" if setup.realtime else "embedded SIL (software Pixhawk + JSBSim, lockstep)"


def _gains_flown(setup: FlightSetup) -> dict:
    """The gains flown, as the mission (after any --gain) sets them over the airframe's own (Table 3) values."""
    m = setup.mission
    return {"airframe": m.airframe, "mission": m.gains, "segments": {s.name: s.gains for s in m.segments if s.gains},
            "overrides": list(setup.gain_overrides), "warnings": gain_warnings(m, setup.airframe)}


class FlightRun:
    """One flight's parts as it goes — log, link, embedded plant, result, and what the report says besides the
    metrics — and the steps of :func:`execute`, in the order it takes them."""

    def __init__(self, setup: FlightSetup):
        self.setup = setup
        self.out = setup.log_dir
        self.out.mkdir(parents=True, exist_ok=True)
        self.status = StatusLine(sys.stderr) if not setup.quiet else StatusLine(open("/dev/null", "w"))
        self.log = FlightLog(self.out / "flight.csv", setup.airframe.outputs)
        self.safe = safe_output(setup.airframe)
        self.plant: SilPlant | None = None
        self.link = None  # a VehicleLink (link/interface.py) once opened
        self.result = FlightResult(False, None, 0.0, 0.0, 0)
        self.extra: dict = {"link": _link_name(setup), "gains": _gains_flown(setup)}
        for w in self.extra["gains"]["warnings"]:
            self.status.event(f"warning: {w}")

    def open_link(self) -> None:
        """Open the link (a free local UDP port for the embedded plant) and, without ``--connect``, start the plant
        that sends to it."""
        setup, status = self.setup, self.status
        self.link = link = open_vehicle_link(setup.connect or "udpin:127.0.0.1:0", airframe=setup.airframe,
                                             tlog=str(self.out / "flight.tlog"), control_rate_hz=setup.rate_hz,
                                             safe_controls=self.safe, output=setup.output)
        link.on_statustext = lambda e: (status.event(f"vehicle {e.severity_name.lower()}: {e.text}")
                                        if e.severity <= WARNING else None)  # PX4's refusals and failsafes
        if setup.connect is None:
            self._start_plant(link.transport.local_address[1])

    def _start_plant(self, port: int) -> None:
        setup, m = self.setup, self.setup.mission
        self.plant = SilPlant(setup.airframe.name, port, seed=setup.seed, wind=setup.wind, initial=m.sil.initial,
                              sets=setup.plant_set, lockstep=not setup.realtime, log_path=self.out / "plant.log",
                              physics_hz=m.sil.physics_hz, sensor_noise=m.sil.sensor_noise).start()
        self.extra["sil"] = {"seed": setup.seed, "wind": setup.wind, "initial": m.sil.initial,
                             "plant_set": setup.plant_set, "plant_command": " ".join(self.plant.cmd)}

    def connect(self) -> None:
        """Wait for the vehicle, request its streams; a real vehicle must be where the mission starts, and someone
        must confirm arming it."""
        setup, link = self.setup, self.link
        _connect(link, self.plant, setup.timeout_s)
        self.status.event(f"connected: {link.vehicle}")
        if setup.gain_overrides:
            self.status.event("gains from the command line: " + " ".join(setup.gain_overrides))
        link.request_streams(rate_hz=setup.rate_hz)
        if setup.connect is not None:
            check_start_condition(link, setup.mission, setup.connect)
            if not confirm_arming(link, setup.connect, setup.mission, setup.yes):
                raise NotConfirmed  # never armed; the report (completed/passed false) is still written

    def enter_offboard(self) -> None:
        """Stream the safe setpoint, arm, enter OFFBOARD.

        In the embedded lockstep SIL every setpoint is a simulation step: the held setpoint then answers each new
        state only (plus a 0.4 s keep-alive, inside the plant's 0.5 s lockstep wait) and the prestream counts
        vehicle time, so one seed reproduces a flight to the bit however busy the machine is
        (tests/runner/test_reproducible.py). Against a real vehicle: 20 Hz, wall or vehicle time."""
        setup, link = self.setup, self.link
        lockstep = setup.connect is None and not setup.realtime
        hold_hz = 2.5 if lockstep else 20.0
        link.hold_setpoint(self.safe, rate_hz=hold_hz)
        link.arm()
        link.start_offboard(self.safe, rate_hz=hold_hz, wall_clock=not lockstep)
        link.hold_setpoint(None)
        self.status.event(f"armed, OFFBOARD: flying {setup.mission.name} ({len(setup.mission.segments)} segments)")

    def fly(self) -> None:
        try:
            self.result = fly_mission(self.link, self.setup.mission, self.setup.airframe, self.log,
                                      status=self.status)
        except FlightAborted as exc:
            self.result = exc.result
            self.status.event(f"aborted: {exc.reason}")

    def interrupted(self, exc: KeyboardInterrupt) -> int:
        """Ctrl-C or SIGTERM: keep the partial flight (when it was interrupted in the air); 130 / 143."""
        self.result = getattr(exc, "result", self.result)
        signame, exit_code = interrupt_exit(exc)
        self.stopped(f"interrupted ({signame})", f"interrupted ({signame}): leaving offboard, closing logs")
        return exit_code

    def stopped(self, reason: str, message: str) -> None:
        self.result.abort_reason = reason
        self.status.event(message)

    def refused(self, exc: Exception, exit_code: int) -> int:
        self.result.abort_reason = str(exc)
        print(f"unicontrol: error: {exc}", file=sys.stderr)
        return exit_code

    def close(self) -> None:
        """Close the link (it leaves offboard), stop the plant, flush and close the log."""
        if self.link is not None:
            try:
                self.link.close()
            except Exception as exc:  # noqa: BLE001 — closing must not hide the flight's outcome
                self.status.event(f"while closing the link: {exc}")
        if self.plant is not None:
            self.plant.stop()
        self.log.close()

    def write_outputs(self) -> dict:
        """The report (before the plots: a failing plot must not cost it), the plots if asked, the summary."""
        setup, out, link, extra = self.setup, self.out, self.link, self.extra
        arrays = self.log.arrays()
        if link is not None:  # everything the vehicle said (STATUSTEXT), seconds from opening the link
            extra["vehicle_messages"] = [{"t_s": round(e.time_s - link.opened_s, 3), "severity": e.severity_name,
                                          "text": e.text} for e in link.vehicle_texts]
        extra["outputs"] = {"log": str(out / "flight.csv"), "tlog": str(out / "flight.tlog"),
                            "report": str(out / "report.json"), "plots": []}
        if self.plant is not None:
            extra["outputs"]["plant_log"] = str(out / "plant.log")
        report = build_report(setup.mission, self.result, arrays, extra)
        self._write_report(report)
        if setup.plot and arrays:
            from .plots import plot_flight

            paths = plot_flight(arrays, setup.airframe.outputs, out, setup.mission.name)
            self.status.event("plots: " + ", ".join(str(p) for p in paths))
            report["outputs"]["plots"] = [str(p) for p in paths]
            self._write_report(report)
        if not setup.quiet:
            print(summary_table(report))
            print(f"log: {out / 'flight.csv'}  tlog: {out / 'flight.tlog'}  report: {out / 'report.json'}")
        return report

    def _write_report(self, report: dict) -> None:
        write_report(report, self.out / "report.json")
        if self.setup.report_path is not None:
            write_report(report, self.setup.report_path)
