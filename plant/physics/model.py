"""The plant's physics: a JSBSim model (airframes/jsbsim) stepped at the physics rate, with the
plant's sensors and wind. JSBSim integrates the rigid body, gravity (WGS-84), atmosphere and
wind; the models' rotor/propeller/aero forces are JSBSim external forces (see the XML files).

Frames: JSBSim's body frame is FRD already; its local frame is NED. Everything leaving this
module is SI and NED/FRD: ``q_nb`` is the Hamilton scalar-first quaternion of the body relative
to NED (the paper's q, Sect. 2), built from JSBSim's Z-Y-X Euler angles.

    plant = Plant(PlantConfig(airframe="quadrotor"))
    plant.set_actuators([0.42] * 4, armed=True)
    for _ in range(1000):
        plant.step()
    plant.truth, plant.sensors

The actuator models (Bulka & Nahon Eq. 58 with the Eq. 64-66 torque signs for the quadrotor; the
slipstream-driven surfaces behind Eq. 60/67 for the fixed-wing) live in the JSBSim system files;
see airframes/jsbsim/README.md for the models, their sources, trims and control power.

PlantConfig and Truth: plant/physics/records.py; the initial condition: plant/physics/initial.py.

Beyond the core interface: ``pop_sensors()`` (bits/GPS accumulated since the previous call, for
readers that skip steps), ``latest_gps``/``gps_count``, ``actuator_state()`` (rpm, deg),
``trim``, ``hanging`` (an air start hanging on the propeller), ``hold(on)``/``held`` (JSBSim's hold-down),
``gusts_fired``, ``sensor_config``, ``step_index``, ``fdm`` (the FGFDMExec), ``info`` (validated model), ``close()``.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import Sequence

import numpy as np

from plant import geo
from plant.physics import initial as ic
from plant.physics.initial import FT, parse_initial
from plant.physics.jsbsim_io import RawReader, load_fdm, patched_model_root
from plant.physics.model_check import ModelInfo, PlantModelError, validate_model
from plant.physics.params import MASS_BALANCE_KNOBS, PlantConfigError, apply_property_knobs, split_sets
from plant.physics.records import PlantConfig, Truth
from unicontrol_data import jsbsim_dir
from plant.rotations import euler_to_q
from plant.sensors.models import GpsFix, SensorConfig, SensorModel, SensorSample
from plant.physics.wind import WindDriver, WindSpecError, parse_wind

__all__ = ["Plant", "PlantConfig", "Truth", "PlantModelError", "PlantConfigError", "SensorSample",
           "GpsFix", "MODEL_ROOT", "AIRFRAMES"]

MODEL_ROOT = jsbsim_dir()  # the bundled models (unicontrol_data: the repository's airframes/jsbsim/)
AIRFRAMES = ("quadrotor", "agile_fixed_wing")
SETTLE_S = 0.6          # ground start: seconds of settling on the contacts before t = 0


class Plant:
    """One JSBSim airframe with sensors and wind (see the module docstring)."""

    def __init__(self, cfg: PlantConfig) -> None:
        self.cfg = cfg
        if cfg.airframe not in AIRFRAMES:
            raise PlantConfigError(f"unknown airframe {cfg.airframe!r}; known: {', '.join(AIRFRAMES)}")
        if not (math.isfinite(cfg.physics_hz) and 50.0 <= cfg.physics_hz <= 20000.0):
            raise PlantConfigError(f"physics_hz {cfg.physics_hz!r} must be within 50..20000")
        self._init_kind, self._init_alt, self._init_speed = parse_initial(cfg.initial)
        self._model_knobs, sensor_sets = split_sets(cfg.sets, cfg.airframe)
        try:
            self._sensor_cfg = SensorConfig.from_sets(sensor_sets)
            self._wind_spec = parse_wind(cfg.wind)
        except WindSpecError:
            raise
        except (ValueError, TypeError) as e:
            raise PlantConfigError(str(e)) from None
        self._tmp: tempfile.TemporaryDirectory | None = None
        root = Path(cfg.model_root) if cfg.model_root else MODEL_ROOT
        self.info: ModelInfo = validate_model(root, cfg.airframe)
        if any(k in self._model_knobs for k in MASS_BALANCE_KNOBS):
            self._tmp = tempfile.TemporaryDirectory(prefix="unicontrol-plant-")
            root = patched_model_root(root, Path(self._tmp.name), cfg.airframe, self._model_knobs)
            self.info = validate_model(root, cfg.airframe)
        self.model_root = root
        self.output_names: tuple[str, ...] = self.info.outputs
        self._motor = tuple(k == "motor" for k in self.info.output_kinds)
        self._dt_us = 1e6 / cfg.physics_hz
        self.reset()

    # ---- construction helpers -------------------------------------------------------------
    def _setup(self) -> None:
        cfg, fdm = self.cfg, self._fdm
        ss = np.random.SeedSequence(int(cfg.seed) % (1 << 64))
        s_sens, s_wind, s_jsb = ss.spawn(3)
        apply_property_knobs(fdm, cfg.airframe, self._model_knobs)
        self._wind = WindDriver(self._wind_spec, np.random.default_rng(s_wind), cfg.physics_hz)
        self._wind.configure(fdm, int(s_jsb.generate_state(1)[0] & 0x7FFFFFFF))
        self._frame = geo.LocalFrame(cfg.home_lat_deg, cfg.home_lon_deg, cfg.home_alt_m)
        self._k = 0
        self._turb_on = False
        for st in self._first_order_states():  # motors stopped, surfaces centred
            fdm[st] = 0.0
            fdm[st + "-prev"] = 0.0
        self._primed = True
        self._set_ic()
        self._primed = self._init_kind != "air"
        if self._init_kind == "ground":
            self.set_actuators([0.0] * len(self.output_names), armed=False)
            for _ in range(int(SETTLE_S * cfg.physics_hz)):
                self._run()
        self.bad_actuator_values = 0
        self._turb_on = True
        self._wind.activate(fdm)
        self._sens = SensorModel(self._sensor_cfg, s_sens, cfg.physics_hz, self._frame, self._raw,
                                 noise=cfg.sensor_noise, airspeed_sensor=cfg.airframe != "quadrotor")
        self._next_evt = min(self._sens.next_event, self._wind.next_gust_step)
        self._truth_k = self._sample_k = -1
        self._last_pop = -1

    def _set_ic(self) -> None:
        cfg, fdm = self.cfg, self._fdm
        ic.set_home(fdm, cfg.home_lat_deg, cfg.home_lon_deg, cfg.home_alt_m)
        self.hanging = False  # a fixed-wing air start below its trim speed hangs nose-up on its propeller
        fdm["forces/hold-down"] = 0.0  # (a restart lets go: the loop that holds a hang holds it again)
        self._raw.hold_specific_force(False)
        if self._init_kind == "ground":
            ic.set_on_ground(fdm, self.info)
        else:
            fdm["ic/h-agl-ft"] = self._init_alt / FT
            if cfg.airframe == "agile_fixed_wing":
                from plant.physics.trim import initial_trim
                self.trim = initial_trim(self, self._init_speed, self._init_alt)
                self.hanging = self.trim is None
            ic.set_flight(fdm, self._init_speed, self.trim, self.hanging)
        if not fdm.run_ic():
            raise PlantModelError(self.info.aircraft_file, "JSBSim run_ic failed")

    # ---- the interface -----------------------------------------------------------------
    @property
    def fdm(self):
        """The JSBSim FGFDMExec (for tests, trim and diagnostics)."""
        return self._fdm

    @property
    def sensor_config(self) -> SensorConfig:
        """The sensor models' configuration (noise densities, rates, delays: plant/sensors/models.py)."""
        return self._sensor_cfg

    @property
    def time_us(self) -> int:
        return int(round(self._k * self._dt_us))

    @property
    def step_index(self) -> int:
        return self._k

    @property
    def held(self) -> bool:
        """Whether the aircraft is held in place (:meth:`hold`)."""
        return bool(self._fdm["forces/hold-down"])

    def hold(self, on: bool) -> None:
        """Hold the aircraft where it is (JSBSim's ``forces/hold-down``: its accelerations are zero, so it keeps
        its position, attitude and — zero — velocity and rates) or let it go. Time, actuators and sensors run
        on; the accelerometer reads the hold's reaction to gravity (``RawReader.hold_specific_force``). The
        software Pixhawk holds a fixed-wing that starts hanging on its propeller until OFFBOARD."""
        self._fdm["forces/hold-down"] = 1.0 if on else 0.0
        self._raw.hold_specific_force(on)
        self._truth_k = self._sample_k = -1  # what was read before no longer holds

    def set_actuators(self, controls: Sequence[float], armed: bool, prime: bool = False) -> None:
        """controls[i] -> output i: motors [0, 1] (0 idle .. 1 max speed), servos [-1, 1].
        NaN/inf -> 0, out of range -> clamped; both counted in ``bad_actuator_values``.
        Disarmed: motors stopped, servos 0. Before the first step of an air start, and with ``prime`` (trim:
        the accelerations at these actuator positions), the motor and servo states start at the commanded
        values instead of slewing to them."""
        bad = 0
        n_in = len(controls)
        for i, motor in enumerate(self._motor):
            v = controls[i] if i < n_in else 0.0
            try:
                v = float(v)
            except (TypeError, ValueError):
                v = math.nan
            lo = 0.0 if motor else -1.0
            if not math.isfinite(v):
                v, bad = 0.0, bad + 1
            elif v < lo:
                v, bad = lo, bad + 1
            elif v > 1.0:
                v, bad = 1.0, bad + 1
            self._ctl[i](v if (armed or motor) else 0.0)
        self._armed_node(1.0 if armed else 0.0)
        self.bad_actuator_values += bad
        if prime or not self._primed:
            self._prime_states()

    def _prime_states(self) -> None:
        fdm = self._fdm
        self._wind.activate(fdm, False)  # never run_ic with turbulence on (see wind.py)
        fdm.run_ic()  # dt = 0: computes the commands, leaves the states
        for state in self._first_order_states():
            cmd = state.replace("-pos-deg", "-cmd-deg") if state.endswith("-pos-deg") else state + "-cmd"
            fdm[state] = fdm[cmd]
            fdm[state + "-prev"] = fdm[cmd]
        fdm.run_ic()
        self._wind.activate(fdm, self._turb_on)
        self._primed = True

    def _first_order_states(self) -> list[str]:
        return sorted(p[:-5] for p in self.info.properties_used if p.endswith("-prev"))

    def step(self) -> None:
        """Advance one physics step (1/physics_hz s)."""
        self._run()
        k = self._k = self._k + 1
        if k >= self._next_evt:
            self._events(k)

    def _events(self, k: int) -> None:
        if k >= self._sens.next_event:
            self._sens.on_step(k)
            if k % 100 == 0 and not math.isfinite(self._raw.alt_msl() + self._raw.u_air()):
                raise FloatingPointError(f"plant state is not finite at step {k} ({self.cfg.airframe})")
        if k >= self._wind.next_gust_step:
            self._wind.fire_gust(self._fdm, k)
        self._next_evt = min(self._sens.next_event, self._wind.next_gust_step)

    @property
    def truth(self) -> Truth:
        if self._truth_k != self._k:
            self._truth = self._make_truth()
            self._truth_k = self._k
        return self._truth

    def _make_truth(self) -> Truth:
        r = self._raw
        lat, lon, alt, vn, ve, vd = r.gps_state()
        return Truth(self.time_us, self._frame.ned_from_geodetic(lat, lon, alt), (vn, ve, vd),
                     euler_to_q(*r.euler()), r.omega_b_rad_s(), r.accel_b_m_s2(), lat, lon, alt, r.airspeed_m_s(),
                     r.on_ground())

    def hil_state(self) -> tuple:
        """What HIL_STATE_QUATERNION carries, straight from JSBSim (no :class:`Truth` object, no local
        position): ``(q_nb, omega_b_rad_s, lat_deg, lon_deg, alt_msl_m, vel_ned_m_s, accel_b_m_s2,
        airspeed_m_s)``, the same values as :attr:`truth`'s fields."""
        r = self._raw
        lat, lon, alt, vn, ve, vd = r.gps_state()
        return (euler_to_q(*r.euler()), r.omega_b_rad_s(), lat, lon, alt, (vn, ve, vd), r.accel_b_m_s2(),
                r.airspeed_m_s())

    @property
    def sensors(self) -> SensorSample:
        """Latest sensor sample; fields_updated bits and gps are those of THIS step."""
        if self._sample_k != self._k:
            self._sample = self._sens.sample(self._k, self.time_us)
            self._sample_k = self._k
        return self._sample

    def pop_sensors(self) -> SensorSample:
        """Latest sample with the bits (and newest GPS fix) of everything updated since the
        previous ``pop_sensors`` call: for readers that do not look at every step."""
        s = self._sens.sample(self._k, self.time_us, since_k=self._last_pop)
        self._last_pop = self._k
        return s

    @property
    def gusts_fired(self) -> int:
        """Discrete gusts fired so far (a ``gust`` wind spec)."""
        return self._wind.gusts_fired

    @property
    def latest_gps(self) -> GpsFix | None:
        return self._sens.gps_latest

    @property
    def gps_count(self) -> int:
        return self._sens.gps_count

    def actuator_state(self) -> dict[str, float]:
        """Current motor speeds (rpm) and surface deflections (deg), by JSBSim property."""
        return {p: self._fdm[p] for p in self._first_order_states()}

    def reset(self) -> None:
        """Back to the initial state with the same seed: a fresh JSBSim instance (JSBSim's own
        reset leaves last-bit differences in its integrator state), so an identical run follows."""
        self._fdm = load_fdm(self.model_root, self.info, self.cfg.physics_hz)
        pm = self._fdm.get_property_manager()
        self._ctl = [pm.get_node(f"hil/control[{i}]").set_double_value for i in range(len(self.output_names))]
        self._armed_node = pm.get_node("hil/armed").set_double_value
        self._raw = RawReader(self._fdm)
        self._run = self._fdm.run
        self.bad_actuator_values = 0
        self.trim = None
        self._setup()

    def close(self) -> None:
        self._fdm = None
        if self._tmp is not None:
            self._tmp.cleanup()
            self._tmp = None
