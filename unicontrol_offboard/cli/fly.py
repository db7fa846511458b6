"""``unicontrol fly MISSION`` — fly a scripted maneuver over MAVLink.

Without ``--connect`` it starts the embedded software HIL (software Pixhawk + JSBSim, lockstep, loopback UDP
on free ports) and stops it afterwards. With ``--connect URL`` it flies whatever is there (a Pixhawk over
serial, PX4 SITL over UDP) and asks before arming unless ``--yes``.

Exit status: 0 the mission's criteria pass, 1 they do not (or the flight aborted), 2 bad input,
130 interrupted by SIGINT (Ctrl-C), 143 by SIGTERM — both after leaving offboard and writing log and report.
"""

from __future__ import annotations

import argparse
import signal
import sys
from pathlib import Path

from .options import check_wind_option, load_with_gains, parse_plant_sets


def add_parser(sub) -> None:
    p = sub.add_parser("fly", help="fly a mission (default: against the embedded software HIL)", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mission", help="mission name (missions/NAME.toml) or path to a .toml file")
    p.add_argument("--connect", metavar="URL", help="fly a real vehicle: PX4 <= v1.13 over MAVLink (udp://:14540, "
                   "udpin:HOST:PORT, udpout:HOST:PORT, tcp:HOST:PORT, serial:/dev/ttyACM0:921600, /dev/ttyACM0:921600) "
                   "or PX4 v1.15+ over uXRCE-DDS (dds://DOMAIN[/NAMESPACE][?px4=1.16&iface=eth0])")
    p.add_argument("--output", choices=("actuators", "wrench"), default="actuators",
                   help="with a dds:// URL: actuators (direct_actuator: ActuatorMotors/ActuatorServos, the default) or "
                        "wrench (thrust_and_torque: our force and moment through PX4's own allocator, multicopters)")
    p.add_argument("--yes", action="store_true", help="with --connect: arm without asking")
    p.add_argument("--report", metavar="PATH", type=Path, help="also write the JSON report here")
    p.add_argument("--log-dir", metavar="DIR", type=Path, help="where the CSV log, .tlog, report and plots go "
                   "(default runs/MISSION)")
    p.add_argument("--plot", action="store_true", help="write PNG figures (position, attitude, actuators)")
    p.add_argument("--realtime", action="store_true", help="SIL: pace the plant to the wall clock (no lockstep)")
    p.add_argument("--seed", type=int, help="SIL: random seed (sensor noise, turbulence)")
    p.add_argument("--wind", metavar="SPEC", help="SIL: wind, e.g. none, steady:N:E:D, turb:3, steady:2:0:0+turb:6")
    p.add_argument("--plant-set", dest="plant_set", action="append", default=[], metavar="NAME=VALUE",
                   help="SIL: plant parameter (model mismatch), e.g. thrust_scale=0.9")
    p.add_argument("--gain", dest="gains", action="append", default=[], metavar="[SEGMENT:]NAME=VALUE",
                   help="controller gain, named as in the paper (K_pp, K_pd, K_ap, K_ad, K_v, K_hp, K_hi, …; K_ap/K_ad "
                        "one value or three comma-separated): NAME=VALUE for the whole flight (also replacing "
                        "the segments' own values), SEGMENT:NAME=VALUE for one segment; recorded in the report")
    p.add_argument("--rate", type=float, metavar="HZ", help="control rate (default: the mission's, 200 Hz)")
    p.add_argument("--timeout", type=float, default=20.0, metavar="S", help="seconds to wait for the vehicle")
    p.set_defaults(func=run)


def _check_link_options(args: argparse.Namespace, airframe) -> None:
    """A dds:// URL parses, and --output wrench only over DDS for an airframe PX4's allocator can fly."""
    from . import UsageError
    from ..link.errors import LinkUrlError
    from ..link.factory import is_dds

    if not is_dds(args.connect):
        if args.output != "actuators":
            raise UsageError("--output wrench: only with --connect dds://… (PX4 v1.15+ over uXRCE-DDS)")
        return
    from ..link.dds import OutputMap, OutputMapError, WrenchNormalisation, WrenchOutputError, parse_dds_url

    try:
        url = parse_dds_url(args.connect)
        OutputMap.from_airframe(airframe, len(url.message_set.idl("actuator_servos")().control))
        if args.output == "wrench":
            WrenchNormalisation(airframe)
    except (LinkUrlError, OutputMapError, WrenchOutputError) as exc:
        raise UsageError(f"--connect {args.connect}: {exc}") from None


def run(args: argparse.Namespace) -> int:
    from . import UsageError
    from ..runner.flight import Terminated
    from ..runner.session_flow import FlightSetup, execute

    mission, airframe = load_with_gains(args.mission, args.gains, sil=args.connect is None, connect=args.connect)
    _check_link_options(args, airframe)
    if args.connect is not None:
        sil_only = [o for o, given in (("--realtime", args.realtime), ("--seed", args.seed is not None),
                                       ("--wind", args.wind is not None), ("--plant-set", bool(args.plant_set)))
                    if given]
        if sil_only:  # silently ignoring them would fly a real vehicle in conditions the user did not ask for
            raise UsageError(f"{', '.join(sil_only)}: only for the embedded SIL, not with --connect")
    if args.wind is not None:
        check_wind_option(args.wind)
    if args.rate is not None and not 10.0 <= args.rate <= 1000.0:
        raise UsageError("--rate must be in [10, 1000] Hz")
    sets = dict(mission.sil.plant_set)
    sets.update(parse_plant_sets(args.plant_set))
    setup = FlightSetup(
        mission=mission, airframe=airframe, connect=args.connect, yes=args.yes,
        log_dir=args.log_dir or Path("runs") / mission.name, report_path=args.report, plot=args.plot,
        realtime=args.realtime, seed=mission.sil.seed if args.seed is None else args.seed,
        wind=args.wind or mission.sil.wind, plant_set=sets, rate_hz=args.rate or mission.control_rate_hz,
        timeout_s=args.timeout, gain_overrides=list(args.gains), output=args.output,
    )

    def on_term(signum, frame):
        raise Terminated  # handled like Ctrl-C, exit status 143

    old = signal.signal(signal.SIGTERM, on_term)
    try:
        return execute(setup)
    finally:
        signal.signal(signal.SIGTERM, old)
