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
from .flight import FlightAborted, FlightResult, StatusLine, fly_mission, interrupt_exit, safe_output
from .report import build_report, summary_table, write_report
from .sil import SilPlant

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


def _confirm(link, setup: FlightSetup) -> bool:
    if setup.yes:
        return True
    if not sys.stdin or not sys.stdin.isatty():
        print("unicontrol: refusing to arm a real vehicle without confirmation (no terminal); use --yes",
              file=sys.stderr)
        return False
    with link.keepalive():
        answer = input(f"Arm {link.vehicle} at {setup.connect} and fly {setup.mission.name}? [y/N] ")
    return answer.strip().lower() in ("y", "yes")


class NotConfirmed(Exception):
    """``--connect`` without ``--yes``: nobody confirmed arming (the answer was no, or there is no terminal)."""


class StartConditionError(Exception):
    """``--connect``: the mission begins in the air but the vehicle reports it is on the ground. Nothing is armed;
    exit status 2."""


LANDED_STATE_WAIT_S = 1.5  # EXTENDED_SYS_STATE is requested at 2 Hz


def _check_start_condition(link, m: Mission, url: str) -> None:
    """Refuse, before arming, to fly an airborne-start mission (a hover or maneuver first, no takeoff) from the
    ground: on a real vehicle a rolling flip commanded on the ground flips it over on its propellers."""
    if not m.starts_in_the_air:
        return
    v = link.vehicle
    end = time.monotonic() + LANDED_STATE_WAIT_S
    while not v.landed_state_known and time.monotonic() < end:
        link.pump(0.05)
    if v.on_ground:
        first = m.segments[0]
        raise StartConditionError(
            f"{m.name} starts in the air (its first segment, {first.name!r}, is a {first.kind}, not a takeoff; its "
            f"SIL plant starts at {m.sil.initial!r}), but the vehicle at {url} reports that it is on the ground: "
            "take off first, or fly a mission that begins with a takeoff segment")
    if not v.landed_state_known:
        print(f"unicontrol: warning: the vehicle at {url} does not report whether it is on the ground "
              f"(no EXTENDED_SYS_STATE); {m.name} starts in the air — be sure it is flying", file=sys.stderr)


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


def gain_warnings(m: Mission, af: Airframe) -> list[str]:
    """Sect. 3.4's stability conditions that the gains flown (the mission's, and each segment's own set) do not
    meet, one line each. The position condition is sufficient, not necessary (control/gains_check.py): a
    warning, not a refusal."""
    from ..control.gains_check import check_conditions

    base = af.gains.with_values(**m.gains)
    sets = [("the mission", base)] + [(f"segment {s.name}", base.with_values(**s.gains)) for s in m.segments if s.gains]
    return [f"{where}: Sect. 3.4 {c.name} condition {c.expression} does not hold (value {c.value:.4g}, limit {c.limit:.4g})"
            for where, g in sets for c in check_conditions(af, g) if not c.holds]


def execute(setup: FlightSetup) -> int:
    m, af = setup.mission, setup.airframe
    out = setup.log_dir
    out.mkdir(parents=True, exist_ok=True)
    status = StatusLine(sys.stderr) if not setup.quiet else StatusLine(open("/dev/null", "w"))
    log = FlightLog(out / "flight.csv", af.outputs)
    safe = safe_output(af)
    plant = None
    link = None
    result = FlightResult(False, None, 0.0, 0.0, 0)
    extra: dict = {"link": setup.connect or "embedded SIL (software Pixhawk + JSBSim, lockstep)" if not setup.realtime
                   else setup.connect or "embedded SIL (real time)"}
    # the gains flown, as the mission (after any --gain) sets them over the airframe's own (Table 3) values
    extra["gains"] = {"airframe": m.airframe, "mission": m.gains,
                      "segments": {s.name: s.gains for s in m.segments if s.gains},
                      "overrides": list(setup.gain_overrides), "warnings": gain_warnings(m, af)}
    for w in extra["gains"]["warnings"]:
        status.event(f"warning: {w}")
    exit_code = 1
    try:
        url = setup.connect or "udpin:127.0.0.1:0"
        link = open_vehicle_link(url, airframe=af, tlog=str(out / "flight.tlog"), control_rate_hz=setup.rate_hz,
                                 safe_controls=safe, output=setup.output)
        link.on_statustext = lambda e: (status.event(f"vehicle {e.severity_name.lower()}: {e.text}")
                                        if e.severity <= WARNING else None)  # PX4's refusals and failsafes
        if setup.connect is None:
            port = link.transport.local_address[1]
            plant = SilPlant(af.name, port, seed=setup.seed, wind=setup.wind, initial=m.sil.initial,
                             sets=setup.plant_set, lockstep=not setup.realtime, log_path=out / "plant.log",
                             physics_hz=m.sil.physics_hz, sensor_noise=m.sil.sensor_noise).start()
            extra["sil"] = {"seed": setup.seed, "wind": setup.wind, "initial": m.sil.initial,
                            "plant_set": setup.plant_set, "plant_command": " ".join(plant.cmd)}
        _connect(link, plant, setup.timeout_s)
        status.event(f"connected: {link.vehicle}")
        if setup.gain_overrides:
            status.event("gains from the command line: " + " ".join(setup.gain_overrides))
        link.request_streams(rate_hz=setup.rate_hz)
        if setup.connect is not None:
            _check_start_condition(link, m, setup.connect)
        if setup.connect is not None and not _confirm(link, setup):
            raise NotConfirmed  # never armed; the report (completed/passed false) is still written below
        # In the embedded lockstep SIL every setpoint is a simulation step: the held setpoint then answers each
        # new state only (plus a 0.4 s keep-alive, inside the plant's 0.5 s lockstep wait) and the prestream
        # counts vehicle time, so one seed reproduces a flight to the bit however busy the machine is
        # (tests/runner/test_reproducible.py). Against a real vehicle: 20 Hz, wall or vehicle time.
        lockstep = setup.connect is None and not setup.realtime
        hold_hz = 2.5 if lockstep else 20.0
        link.hold_setpoint(safe, rate_hz=hold_hz)
        link.arm()
        link.start_offboard(safe, rate_hz=hold_hz, wall_clock=not lockstep)
        link.hold_setpoint(None)
        status.event(f"armed, OFFBOARD: flying {m.name} ({len(m.segments)} segments)")
        try:
            result = fly_mission(link, m, af, log, status=status)
        except FlightAborted as exc:
            result = exc.result
            status.event(f"aborted: {exc.reason}")
    except KeyboardInterrupt as exc:
        result = getattr(exc, "result", result)  # the partial flight, when it was interrupted in the air
        signame, exit_code = interrupt_exit(exc)  # 130 SIGINT, 143 SIGTERM (128 + signal)
        result.abort_reason = f"interrupted ({signame})"
        status.event(f"interrupted ({signame}): leaving offboard, closing logs")
    except NotConfirmed:
        result.abort_reason = "not confirmed"
        status.event("not confirmed: not arming")
    except StartConditionError as exc:
        result.abort_reason = str(exc)
        print(f"unicontrol: error: {exc}", file=sys.stderr)
        exit_code = 2  # the mission cannot be flown from where the vehicle is: bad input, nothing armed
    except SilPlantExited as exc:
        result.abort_reason = str(exc)
        print(f"unicontrol: error: {exc}", file=sys.stderr)
        if exc.returncode == 2:
            exit_code = 2  # the plant refused its options (--wind, --plant-set, mission [sil]): bad input
    except LinkError as exc:
        result.abort_reason = f"link: {exc}"
        status.event(f"unicontrol: {exc}")
        if plant is not None and not plant.alive():
            status.event("the SIL plant exited:\n" + plant.output_tail())
    finally:
        if link is not None:
            try:
                link.close()
            except Exception as exc:  # noqa: BLE001 — closing must not hide the flight's outcome
                status.event(f"while closing the link: {exc}")
        if plant is not None:
            plant.stop()
        log.close()
    arrays = log.arrays()
    if link is not None:  # everything the vehicle said (STATUSTEXT), seconds from opening the link
        extra["vehicle_messages"] = [{"t_s": round(e.time_s - link.opened_s, 3), "severity": e.severity_name,
                                      "text": e.text} for e in link.vehicle_texts]
    extra["outputs"] = {"log": str(out / "flight.csv"), "tlog": str(out / "flight.tlog"),
                        "report": str(out / "report.json"), "plots": []}
    if plant is not None:
        extra["outputs"]["plant_log"] = str(out / "plant.log")
    report = build_report(m, result, arrays, extra)

    def write_reports() -> None:
        write_report(report, out / "report.json")
        if setup.report_path is not None:
            write_report(report, setup.report_path)

    write_reports()  # before the plots: a failing plot must not cost the report
    if setup.plot and arrays:
        from .plots import plot_flight

        paths = plot_flight(arrays, af.outputs, out, m.name)
        status.event("plots: " + ", ".join(str(p) for p in paths))
        report["outputs"]["plots"] = [str(p) for p in paths]
        write_reports()
    if not setup.quiet:
        print(summary_table(report))
        print(f"log: {out / 'flight.csv'}  tlog: {out / 'flight.tlog'}  report: {out / 'report.json'}")
    if exit_code in (2, 130, 143):
        return exit_code
    return 0 if report["passed"] else 1
