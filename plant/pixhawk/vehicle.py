"""The software Pixhawk: a MAVLink 2 vehicle that behaves like PX4 v1.13 towards an offboard computer (§4),
composed of parts that each own their state and talk through method calls and events, not back-references:

===============  ==========================================  ===============================================
part             module                                      owns
===============  ==========================================  ===============================================
``params``       :mod:`plant.pixhawk.params`                 the parameter values (PX4 names where PX4 has them)
``estimator``    :mod:`plant.pixhawk.estimator`              the truth samples and the estimate's errors
``commander``    :mod:`plant.pixhawk.commander`              arming, selected/flown mode, offboard-loss
                                                             failsafe, termination/lockdown, auto-disarm
``flight``       :mod:`plant.pixhawk.flight`                 the clock, the offboard setpoint, the outputs; it
                 (+ :mod:`~plant.pixhawk.land_detector`,     runs the land detector and the Hold/Land
                 :mod:`~plant.pixhawk.nav`)                  controllers each tick
``hil``          :mod:`plant.pixhawk.hil_peer`               the HIL link to the plant's bridge and the raw
                                                             sensors it brought
``mavlink``      :mod:`plant.pixhawk.mavlink_face`           the MAVLink links, their streams
                                                             (:mod:`~plant.pixhawk.telemetry`), counters and
                                                             what it announces
``dds``          :mod:`plant.pixhawk.dds`                    with ``dds=DdsConfig(...)``: PX4 v1.15+'s
                                                             uXRCE-DDS face (its topics, counters); None
                                                             without
===============  ==========================================  ===============================================

The commander knows no protocol: the MAVLink face turns commands, mode changes and actuator setpoints into its
calls (:class:`plant.pixhawk.commander.Commander`) and its events into HEARTBEAT and STATUSTEXT; the DDS face does
the same beside it, and makes the vehicle a PX4 v1.14+ one (the commander's ``loss_action_v1_16`` and
``any_mode_disarmed`` rules) — its MAVLink face (a ground station) then speaks for that vehicle. The lockstep loop (:mod:`plant.pixhawk.runner`) runs the vehicle
against the plant. Bad input is counted (:class:`PixhawkStats`), never fatal.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from plant.pixhawk.airframe import PixhawkAirframe
from plant.pixhawk.commander import Commander, loss_action_v1_13, loss_action_v1_16
from plant.pixhawk.estimator import Estimator, EstimatorConfig, LocalTangent
from plant.pixhawk.flight import FlightStack
from plant.pixhawk.hil_peer import HilPeer
from plant.pixhawk.land_detector import LandDetector
from plant.pixhawk.mavlink_face import MavlinkFace
from plant.pixhawk.nav import Navigator
from plant.pixhawk.params import ParamStore, estimator_config


@dataclass
class PixhawkStats:
    """Counters of what came in and what was done with it (bad input is counted, never fatal)."""

    setpoints: int = 0
    setpoints_applied: int = 0
    refused_disarmed: int = 0
    refused_not_offboard: int = 0
    refused_not_forwarded: int = 0  # MAV_FWDEXTSP = 0: dropped, no offboard signal
    rejected_nan: int = 0
    rejected_range: int = 0
    clamped: int = 0
    bad_group: int = 0
    wrong_target: int = 0
    unsupported_setpoint: int = 0
    unsupported_commands: int = 0
    commands: int = 0
    params_unknown: int = 0
    params_rejected: int = 0
    unhandled: int = 0
    failsafes: int = 0
    last_offboard_gap_s: float = 0.0
    links: tuple = ()

    def bad_frames_total(self) -> int:
        return sum(l.stats.bad_frames + l.stats.unknown_ids for l in self.links) & 0xFFFF

    def as_dict(self) -> dict:
        d = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "links"}
        for i, l in enumerate(self.links):
            d[f"link{i}"] = {**l.stats.as_dict(), **l.transport.stats.as_dict()}
        return d


class SoftwarePixhawk:
    """The vehicle: its parts (``params``, ``estimator``, ``commander``, ``flight``, ``hil``, ``mavlink``) wired
    together, and the summary the command line shows."""

    def __init__(self, *, airframe: PixhawkAirframe, output_names, hil_link, home,
                 in_air: bool = False, seed: int = 0, params: dict | None = None, sensor_noise: bool = True,
                 system_id: int = 1, log=print, dds=None):
        """``airframe``: the autopilot's own figures (MAV_TYPE, Hold/Land geometry), from the plant's JSBSim
        model (:func:`plant.pixhawk.airframe.from_model`); ``home``: (lat, lon, alt) of the local origin; ``in_air``:
        an air start (armed, in Hold); ``dds``: a :class:`plant.pixhawk.dds.face.DdsConfig` for the DDS face."""
        names = tuple(output_names)
        self.estimator_resets = 0  # estimator reconfigurations (VehicleOdometry.reset_counter)
        origin = LocalTangent(*home)
        self.estimator = Estimator(origin, EstimatorConfig(), seed)
        overrides = {"MAV_TYPE": airframe.mav_type, "SIM_SENS_NOISE": int(sensor_noise), "MAV_SYS_ID": system_id}
        overrides.update(params or {})
        self.params = ParamStore(overrides, on_change=self._param_changed)
        self.estimator.configure(estimator_config(self.params))
        estimator = self.estimator
        v1_14 = dds is not None
        self.commander = Commander(self.params, preflight_ok=lambda: estimator.ready, in_air=in_air,
                                   loss_action=loss_action_v1_16 if v1_14 else loss_action_v1_13,
                                   any_mode_disarmed=v1_14)
        self.flight = FlightStack(commander=self.commander, estimator=estimator, params=self.params,
                                  navigator=Navigator(airframe, names, restart=in_air),
                                  land_detector=LandDetector(airframe, names, landed=not in_air), output_names=names)
        self.commander.subscribe(self.flight.on_commander)
        self.hil = HilPeer(hil_link, flight=self.flight, commander=self.commander, estimator=estimator,
                           n_outputs=len(names))
        self.mavlink = MavlinkFace(stats=PixhawkStats(), commander=self.commander, flight=self.flight,
                                   sensors=self.hil, estimator=estimator, params=self.params, home=origin,
                                   mav_type=airframe.mav_type, output_names=names, system_id=system_id, log=log)
        self.dds = None
        if dds is not None:
            from plant.pixhawk.dds.face import DdsFace  # cyclonedds only when asked for
            self.dds = DdsFace(dds, airframe=airframe, output_names=names, commander=self.commander,
                               flight=self.flight, estimator=estimator, params=self.params, system_id=system_id,
                               resets=lambda: self.estimator_resets, log=log)

    def _param_changed(self, name: str, value: float) -> None:
        if name.startswith("EST_") and hasattr(self, "params"):
            self.estimator.configure(estimator_config(self.params))
            self.estimator_resets += 1

    # ------------------------------------------- what the command line uses
    @property
    def compid(self) -> int:
        return self.mavlink.compid

    def add_link(self, name: str, link, default_hz: dict) -> None:
        self.mavlink.add_link(name, link, default_hz)

    @property
    def links(self) -> dict:
        return self.mavlink.links

    @property
    def stats(self) -> "PixhawkStats":
        return self.mavlink.stats

    @property
    def armed(self) -> bool:
        return self.commander.armed

    def mode_name(self) -> str:
        """The flown mode (PX4's nav state), e.g. ``OFFBOARD``, ``HOLD``, ``LAND``, ``MANUAL``."""
        return self.commander.mode
