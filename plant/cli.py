"""``unicontrol-plant`` (also ``python -m plant``): the JSBSim plant as PX4's simulator or as a
software Pixhawk.

    unicontrol-plant --airframe NAME [--mode pixhawk|hil] [--mavlink URL] [--gcs URL] [--hil URL]
                     [--lockstep|--realtime] [--wind SPEC] [--seed N] [--set NAME=VALUE ...]
                     [--initial ground|air:ALT_M:SPEED_M_S]

``--mode pixhawk`` (default): a MAVLink 2 vehicle like PX4 SITL, sending to ``--mavlink`` (default
``udpout:127.0.0.1:14540``, MAVSDK's ``udpin://0.0.0.0:14540``) and ``--gcs`` (default
``udpout:127.0.0.1:14550``; ``none`` disables it); ``serial:DEVICE:BAUD`` for a serial link.
``--mode hil``: the simulator for a real PX4, ``--hil tcpin:HOST:4560`` (TCP server, PX4 connects;
lockstep when PX4 asks for it) or ``--hil serial:DEVICE:BAUD`` (HITL, real time).

URLs (mavio/url.py, the same on the offboard side): ``udpin:`` listens, ``udpout:`` sends, ``tcpin:`` is a
TCP server, ``tcp:``/``tcpout:`` a client, ``serial:DEVICE:BAUD``. ``tcp:HOST:PORT`` used to mean a server
here: it is refused with a message naming ``tcpin:``. A UDP link answers one partner only: ``udpout`` its
destination, ``udpin`` the first sender of a valid MAVLink 2 frame (replaced after 3 s of its silence);
datagrams from anyone else are dropped and counted (mavio/udp.py).

``--dds``: the software Pixhawk is a PX4 v1.15+ towards the offboard process over uXRCE-DDS instead of MAVLink
(plant/pixhawk/dds/: PX4's topics, types and QoS of ``--px4 1.15|1.16|1.17|1.18`` — default 1.16, the newest
stable —, or ``--px4 1.14``, a vehicle without actuator_motors for the offboard side's refusal), on DDS domain
``--dds-domain N`` (default 0) under ``--dds-namespace uav_N`` (default none); Cyclone stays on 127.0.0.1
unless ``--dds-iface ADDRESS|NAME`` names an interface (``--dds-peer ADDRESS``: unicast discovery peers).
Lockstep as over MAVLink: one period per ActuatorMotors (thrust_and_torque: VehicleTorqueSetpoint). A
``--gcs`` MAVLink link may stay. READY then says ``dds_domain=N dds_namespace=NS px4=1.16 dds_iface=...``.

``--set NAME=VALUE`` sets a software-Pixhawk parameter when NAME is one (e.g. ``COM_OF_LOSS_T``,
``EST_POS_NE_SD``; see plant/pixhawk/params.py), otherwise a plant parameter (model mismatch,
sensor knobs: plant/physics/params.py, plant/sensors/models.py).

``--lockstep`` (default in pixhawk mode): real time until the first SET_ACTUATOR_CONTROL_TARGET,
then one control period per actuator message (from the messages' control-clock stamps, else
SIM_LOCKSTEP_DT = 5 ms), back to real time when the next one is 0.5 s late; ``--frozen-start``
holds the world until the first one instead (bit-reproducible runs). See plant/pixhawk/runner.py.

Starting it from another process on free ports: the parent binds its own UDP port (port 0) and
passes ``--mavlink udpout:127.0.0.1:PORT``; the plant sends from a free port of its own and answers
that port only. ``udpin:127.0.0.1:0`` and ``tcpin:127.0.0.1:0`` bind free ports here. When the
links are open the plant prints one line on stdout::

    READY mode=pixhawk airframe=quadrotor mavlink=udpout:127.0.0.1:14540 mavlink_local_port=43122 gcs=... gcs_local_port=...

(HIL mode: ``READY mode=hil airframe=... hil=tcpin:127.0.0.1:4560 hil_port=4560``) and, with ``--ready-file PATH``,
writes the same fields as JSON to PATH (atomically). SIGINT/SIGTERM stop it cleanly; the last stdout
line is ``STATS {json}`` (counters, including bad input). A one-line status goes to stderr every
second (``--quiet`` silences it).
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import time

from mavio import LinkUrlError, TransportError, parse_url
from mavio.url import refuse_old_tcp_server
from plant.pixhawk.dds import options as dds_options
from plant.pixhawk.params import PARAMS, READ_ONLY, SENSOR_MIRRORS

PARAM_NAMES = {p.name for p in PARAMS}


def _parser() -> argparse.ArgumentParser:
    head, _, rest = __doc__.partition("\n\n")
    p = argparse.ArgumentParser(prog="unicontrol-plant", description=head, epilog=rest.replace("``", ""),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--airframe", required=True,
                   help="JSBSim model to fly: airframes/jsbsim/aircraft/NAME/NAME.xml (quadrotor, agile_fixed_wing); "
                        "the plant never reads the controller's airframes/*.toml")
    p.add_argument("--mode", choices=("pixhawk", "hil"), default="pixhawk")
    p.add_argument("--mavlink", default="udpout:127.0.0.1:14540",
                   help="offboard link URL (pixhawk mode): udpout:HOST:PORT, udpin:HOST:PORT, serial:DEVICE:BAUD")
    p.add_argument("--gcs", default="udpout:127.0.0.1:14550", help="ground-station link URL or 'none'")
    p.add_argument("--hil", default="tcpin:127.0.0.1:4560",
                   help="HIL link URL (hil mode): tcpin:HOST:PORT (a TCP server PX4 connects to) or serial:DEVICE:BAUD")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--lockstep", dest="lockstep", action="store_true", default=True,
                   help="advance one control period per actuator message (default)")
    g.add_argument("--realtime", dest="lockstep", action="store_false", help="pace to the wall clock")
    p.add_argument("--frozen-start", action="store_true",
                   help="lockstep: hold the world until the first actuator message (bit-reproducible runs)")
    p.add_argument("--wind", default="none", help="wind spec passed to the plant")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                   help="a software-Pixhawk parameter (COM_OF_LOSS_T, EST_*, ...) or a plant knob")
    p.add_argument("--initial", default="ground",
                   help="ground | air:ALT_M:SPEED_M_S (a fixed-wing below its trim speed hangs on its propeller; "
                        "as a software Pixhawk the plant holds it there until 0.2 s into OFFBOARD, in hil mode "
                        "nothing holds it)")
    p.add_argument("--physics-hz", type=float, default=1000.0)
    p.add_argument("--no-noise", action="store_true", help="sensors without noise")
    p.add_argument("--home", default="45.5048,-73.5772,30.0", help="LAT,LON,ALT_M of home")
    p.add_argument("--hil-dt-ms", type=float, default=4.0, help="hil mode: simulation ms per HIL_SENSOR")
    p.add_argument("--exchange-ms", type=float, default=5.0,
                   help="pixhawk mode: simulation ms per in-process HIL exchange (default 5 = one 200 Hz control "
                        "period; the software Pixhawk's estimate needs no 1 kHz IMU, the physics still runs at "
                        "--physics-hz)")
    p.add_argument("--hil-channels", default="",
                   help="hil mode: comma list of output functions per channel, '-' reverses a servo (default: "
                        "the model's outputs in order, each surface reversed whose positive command gives a "
                        "negative moment, as PX4 expects positive servo = positive moment)")
    p.add_argument("--keep-state", action="store_true",
                   help="hil mode: a PX4 that reconnects flies on from where the last one left the vehicle "
                        "(default: the plant starts over at its initial condition)")
    p.add_argument("--sysid", type=int, default=1)
    dds_options.add_arguments(p)
    p.add_argument("--duration", type=float, default=None, help="stop after this much simulation time [s]")
    p.add_argument("--ready-file", default=None)
    p.add_argument("--quiet", action="store_true")
    return p


def _value(text: str):
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def _split_sets(items):
    params, plant_sets = {}, {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name:
            raise ValueError(f"--set {item!r}: expected NAME=VALUE")
        if name in READ_ONLY:
            hint = f" (set the plant knob {SENSOR_MIRRORS[name]})" if name in SENSOR_MIRRORS else ""
            raise ValueError(f"--set {name}: read-only parameter{hint}")
        (params if name in PARAM_NAMES else plant_sets)[name] = _value(value)
    return params, plant_sets


def _home(text: str) -> tuple[float, float, float]:
    try:
        lat, lon, alt = (float(x) for x in text.split(","))
    except ValueError:
        raise ValueError(f"--home {text!r}: expected LAT,LON,ALT_M") from None
    return lat, lon, alt


class _Stop:
    def __init__(self):
        self.flag = False

    def __call__(self) -> bool:
        return self.flag

    def set(self, *_):
        self.flag = True


def _announce(fields: dict, ready_file: str | None) -> None:
    """The ready file first (atomically), then the READY line: whichever a parent waits for, both exist."""
    if ready_file:
        tmp = ready_file + ".tmp"
        with open(tmp, "w") as f:
            json.dump(fields, f)
        os.replace(tmp, ready_file)
    print("READY " + " ".join(f"{k}={v}" for k, v in fields.items()), flush=True)


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    try:
        params, plant_sets = _split_sets(args.sets)
        lat, lon, alt = _home(args.home)
        for option, url in (("--mavlink", args.mavlink), ("--gcs", args.gcs), ("--hil", args.hil)):
            refuse_old_tcp_server(option, url)
        dds = dds_options.config(args)
    except ValueError as e:
        print(f"unicontrol-plant: {e}", file=sys.stderr)
        return 2
    log = (lambda *a, **k: None) if args.quiet else (lambda text: print(text, file=sys.stderr, flush=True))
    try:
        from plant.physics.model import Plant, PlantConfig, PlantModelError
    except ImportError as e:
        print(f"unicontrol-plant: cannot load the physics: {e}", file=sys.stderr)
        return 2
    try:
        cfg = PlantConfig(airframe=args.airframe, physics_hz=args.physics_hz, seed=args.seed, sets=plant_sets,
                          wind=args.wind, initial=args.initial, home_lat_deg=lat, home_lon_deg=lon,
                          home_alt_m=alt, sensor_noise=not args.no_noise)
        plant = Plant(cfg)
    except (ValueError, KeyError, OSError, PlantModelError) as e:
        print(f"unicontrol-plant: {e}", file=sys.stderr)
        return 2
    stop = _Stop()
    signal.signal(signal.SIGINT, stop.set)
    signal.signal(signal.SIGTERM, stop.set)
    try:
        if args.mode == "hil":
            return _run_hil(args, plant, stop, log)
        return _run_pixhawk(args, plant, cfg, params, stop, log, dds)
    except (TransportError, LinkUrlError) as e:
        print(f"unicontrol-plant: {e}", file=sys.stderr)
        return 2
    except ValueError as e:  # bad parameter values, channel maps, airframe files
        print(f"unicontrol-plant: {e}", file=sys.stderr)
        return 2


def _local_port(transport):
    """The port a socket transport is bound to (the one to give a peer when it was 0), else ''."""
    address = getattr(transport, "local_address", None)
    return address[1] if address else ""


def _status_writer(quiet: bool):
    tty = sys.stderr.isatty()

    def write(text: str) -> None:
        if quiet:
            return
        sys.stderr.write(("\r\x1b[K" + text) if tty else (text + "\n"))
        sys.stderr.flush()
    return write


def _run_pixhawk(args, plant, cfg, params, stop, log, dds=None) -> int:
    from plant.pixhawk.runner import build_software_pixhawk
    gcs = None if args.gcs.lower() == "none" else args.gcs
    exchange_steps = max(1, int(round(args.exchange_ms * args.physics_hz / 1000.0)))
    dds_errors = ()
    if dds is not None:
        from cyclonedds.core import DDSException
        dds_errors = (DDSException,)
    try:
        loop = build_software_pixhawk(plant, cfg, mavlink_url=args.mavlink, gcs_url=gcs, lockstep=args.lockstep,
                                      params=params, frozen_start=args.frozen_start, system_id=args.sysid, log=log,
                                      exchange_steps=exchange_steps, dds=dds)
    except dds_errors as e:  # the domain / interface could not be used
        print(f"unicontrol-plant: --dds on domain {dds.domain} (--dds-iface {dds.interface or '127.0.0.1'}): {e}",
              file=sys.stderr)
        return 2
    fields = {"mode": "pixhawk", "airframe": args.airframe}
    if loop.px.dds is not None:
        fields.update(loop.px.dds.describe())
    for name, link in loop.px.links.items():
        fields[name if name == "gcs" else "mavlink"] = link.transport.url.text
        fields[("gcs" if name == "gcs" else "mavlink") + "_local_port"] = _local_port(link.transport)
    _announce(fields, args.ready_file)
    write = _status_writer(args.quiet)
    wall0 = time.monotonic()

    def status(lp) -> None:
        px, t = lp.px, lp.plant.time_us / 1e6
        tr = lp.plant.truth
        bad = sum(l.stats.bad_frames + l.stats.unknown_ids + l.transport.stats.foreign_datagrams for l in lp.links)
        sp = px.stats.setpoints if px.dds is None else px.dds.stats.motors + px.dds.stats.torque_setpoints
        write(f"t={t:8.2f}s x{t / max(1e-9, time.monotonic() - wall0):5.2f} {lp.mode:8s} {px.mode_name():8s} "
              f"{'ARMED' if px.armed else 'disarmed'} alt={tr.alt_msl_m - cfg.home_alt_m:7.2f}m "
              f"sp={sp} bad={bad} fs={px.stats.failsafes}")
    try:
        loop.run(stop, max_sim_s=args.duration, status=status)
    finally:
        stats = loop.px.stats.as_dict()
        stats.update(sim_time_s=loop.plant.time_us / 1e6, lockstep_periods=loop.lockstep_periods,
                     lockstep_fallbacks=loop.fallbacks, hil_lockstep_timeouts=loop.bridge.stats.lockstep_timeouts)
        if loop.px.dds is not None:
            stats["dds"] = loop.px.dds.stats.as_dict()
        if not args.quiet and sys.stderr.isatty():
            sys.stderr.write("\n")
        try:
            print("STATS " + json.dumps(stats), flush=True)
        except BrokenPipeError:  # the parent stopped reading
            pass
        for link in loop.links:
            link.close()
    return 0


def hil_channels(plant) -> list[str]:
    """The default HIL channel map: the model's outputs in order (PX4 output functions: HIL_ACT_FUNCn / the
    mixer), each control surface reversed whose positive command gives a negative moment in the model
    (``pixhawk/surface[i]/sign``) — PX4 takes a positive servo command to mean a positive moment (roll right,
    nose up, nose right), as px4-jsbsim-bridge reverses JSBSim's surfaces."""
    from plant.pixhawk.airframe import from_model

    af = from_model(plant.info)
    reversed_outputs = {s.output for s in af.surfaces if s.sign < 0}
    return [("-" if i in reversed_outputs else "") + name for i, name in enumerate(plant.output_names)]


def _run_hil(args, plant, stop, log) -> int:
    from mavio import Endpoint
    from plant.hil.bridge import HilBridge, run_hil
    kind = parse_url(args.hil).kind
    link = Endpoint.open(args.hil, args.sysid, 51)
    transport = link.transport
    steps = max(1, int(round(args.hil_dt_ms * args.physics_hz / 1000.0)))
    channels = [c.strip() for c in args.hil_channels.split(",")] if args.hil_channels else hil_channels(plant)
    serial = kind == "serial"
    bridge = HilBridge(plant, link, steps_per_exchange=steps, channels=channels,
                       allow_lockstep=kind in ("tcpin", "tcpout") and args.lockstep, heartbeat_s=1.0 if serial else 0.0,
                       log=log)
    log("hil channels: " + ",".join(channels))
    if getattr(plant, "hanging", False):
        log("warning: the fixed-wing starts hanging on its propeller, and as PX4's simulator nothing holds it there "
            "(only the software Pixhawk mode does, until OFFBOARD): it falls from the first exchange")
    _announce({"mode": "hil", "airframe": args.airframe, "hil": transport.url.text,
               "hil_port": _local_port(transport)}, args.ready_file)
    write = _status_writer(args.quiet)

    def status(b) -> None:
        s = b.stats
        write(f"t={b.plant.time_us / 1e6:8.2f}s {'LOCKSTEP' if b.lockstep else 'REALTIME'} "
              f"{'connected' if transport.connected else 'waiting for PX4'} {'ARMED' if b.armed else 'disarmed'} "
              f"sensor={s.sensor_msgs} act={s.actuator_msgs} timeouts={s.lockstep_timeouts} "
              f"bad={b.link.stats.bad_frames}")
    end_us = None if args.duration is None else plant.time_us + int(args.duration * 1e6)
    try:
        run_hil(bridge, lambda: stop() or (end_us is not None and plant.time_us >= end_us),
                steps / args.physics_hz, status=status, restart_on_reconnect=not args.keep_state)
    finally:
        s = bridge.stats
        link_stats = bridge.link.stats
        print("STATS " + json.dumps({**s.__dict__, **link_stats.as_dict(), **transport.stats.as_dict(),
                                     "sim_time_s": plant.time_us / 1e6}), flush=True)
        transport.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
