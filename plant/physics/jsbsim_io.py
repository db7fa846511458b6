"""JSBSim access for plant/physics/model.py: loading a validated model with JSBSim's log captured,
the mass-balance patch for the mass/inertia/CG knobs and cached property readers in SI units (the initial
condition is plant/physics/initial.py, the rotations plant/rotations.py)."""

from __future__ import annotations

import os
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Mapping

os.environ.setdefault("JSBSIM_DEBUG", "0")  # no banner / startup chatter
import jsbsim  # noqa: E402

from plant.physics.model_check import ModelInfo, PlantModelError, check_properties  # noqa: E402
from plant.physics.params import patch_mass_balance  # noqa: E402
from plant.rotations import euler_to_q, rotate_inverse  # noqa: E402

FT = 0.3048


class _CaptureLogger(jsbsim.FGLogger):
    """Collects JSBSim's log records so a load failure can be reported in one exception."""

    def __init__(self) -> None:
        super().__init__()
        self.records: list[tuple[int, str]] = []
        self._cur: list[str] = []
        self._lvl = 0

    def set_level(self, level) -> None:
        self._lvl, self._cur = int(level), []

    def file_location(self, filename, line) -> None:
        self._cur.append(f"{filename}:{line}: ")

    def message(self, message) -> None:
        self._cur.append(message)

    def format(self, fmt) -> None:
        pass

    def flush(self) -> None:
        if self._cur and len(self.records) < 200:
            self.records.append((self._lvl, "".join(self._cur).strip()))
        self._cur = []


class RawReader:
    """Cached JSBSim property nodes -> SI values (what the sensor models sample)."""

    def __init__(self, fdm) -> None:
        pm = fdm.get_property_manager()
        g = lambda p: pm.get_node(p).get_double_value  # noqa: E731
        self._a = (g("accelerations/a-pilot-x-ft_sec2"), g("accelerations/a-pilot-y-ft_sec2"),
                   g("accelerations/a-pilot-z-ft_sec2"))
        self._wi = (g("velocities/pi-rad_sec"), g("velocities/qi-rad_sec"), g("velocities/ri-rad_sec"))
        self._w = (g("velocities/p-rad_sec"), g("velocities/q-rad_sec"), g("velocities/r-rad_sec"))
        self._e = (g("attitude/phi-rad"), g("attitude/theta-rad"), g("attitude/psi-rad"))
        self._pos = (g("position/lat-geod-deg"), g("position/long-gc-deg"), g("position/h-sl-meters"))
        self._v = (g("velocities/v-north-fps"), g("velocities/v-east-fps"), g("velocities/v-down-fps"))
        self._u, self._rho, self._vt = g("velocities/u-aero-fps"), g("atmosphere/rho-slugs_ft3"), g("velocities/vt-fps")
        self._gear = (g("forces/fbx-gear-lbs"), g("forces/fby-gear-lbs"), g("forces/fbz-gear-lbs"))
        self._a_nodes, self._grav = self._a, g("accelerations/gravity-ft_sec2")

    def hold_specific_force(self, on: bool) -> None:
        """While JSBSim holds the aircraft down (``forces/hold-down``) it zeroes the accelerations, and the
        accelerometer property with them, as in free fall; held in place, an accelerometer reads what holds it:
        minus gravity in the body, f_b = C_bi (0, 0, −g). ``on``: read that (the attitude does not change while
        held); off: the JSBSim properties again."""
        if not on:
            self._a = self._a_nodes
            return
        f = rotate_inverse(euler_to_q(*self.euler()), (0.0, 0.0, -self._grav()))
        self._a = tuple((lambda v=v: v) for v in f)  # ft/s^2, as the JSBSim nodes

    def accel_b_m_s2(self) -> tuple[float, float, float]:
        """Specific force in body FRD (what an accelerometer at the CG reads; the hold's while held)."""
        ax, ay, az = self._a
        return (ax() * FT, ay() * FT, az() * FT)

    def omega_b_rad_s(self) -> tuple[float, float, float]:
        """Body rates relative to the local NED frame (JSBSim's p, q, r)."""
        p, q, r = self._w
        return (p(), q(), r())

    def airspeed_m_s(self) -> float:
        return self._vt() * FT

    def on_ground(self) -> bool:
        """Whether a contact carries load (any gear force)."""
        gx, gy, gz = (f() for f in self._gear)
        return (gx * gx + gy * gy + gz * gz) > 1e-12

    def imu(self):
        ax, ay, az = self._a
        p, q, r = self._wi
        return (ax() * FT, ay() * FT, az() * FT, p(), q(), r())

    def euler(self):
        a, b, c = self._e
        return (a(), b(), c())

    def alt_msl(self) -> float:
        return self._pos[2]()

    def u_air(self) -> float:
        return self._u() * FT

    def rho(self) -> float:
        return self._rho() * 515.3788

    def gps_state(self):
        la, lo, h = self._pos
        vn, ve, vd = self._v
        return (la(), lo(), h(), vn() * FT, ve() * FT, vd() * FT)


def patched_model_root(root: Path, dst: Path, airframe: str, knobs: Mapping[str, float]) -> Path:
    """JSBSim reads mass properties only from XML: copy the model to ``dst`` and patch its mass
    balance with the mass/inertia/CG knobs."""
    for sub in ("aircraft", "systems", "engine"):
        if (root / sub).is_dir():
            shutil.copytree(root / sub, dst / sub)
    afile = dst / "aircraft" / airframe / f"{airframe}.xml"
    tree = ET.parse(afile)
    patch_mass_balance(tree.getroot(), knobs, str(afile))
    tree.write(afile)
    return dst


def load_fdm(root: Path, info: ModelInfo, physics_hz: float):
    """A new FGFDMExec with the model loaded at ``1/physics_hz``; PlantModelError on failure."""
    old = jsbsim.get_logger()
    cap = _CaptureLogger()
    jsbsim.set_logger(cap)
    try:
        fdm = jsbsim.FGFDMExec(str(root))
        fdm.set_debug_level(0)
        fdm.disable_output()
        fdm.set_dt(1.0 / physics_hz)  # before loading: FCS components keep the dt they see
        ok = fdm.load_model(info.name)
    except jsbsim.BaseError as e:
        raise PlantModelError(info.aircraft_file, f"JSBSim refused the model: {e}") from None
    finally:
        jsbsim.set_logger(old)
    if not ok:
        errs = "; ".join(m for lvl, m in cap.records if lvl >= 3) or "load_model returned False"
        raise PlantModelError(info.aircraft_file, f"JSBSim could not load the model: {errs}")
    check_properties(fdm, info)
    return fdm
