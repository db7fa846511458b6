"""Options that ``fly`` and ``sweep`` share, checked the same way for both: the mission named on the command line
with its ``--gain`` overrides, ``--plant-set NAME=VALUE`` items and the ``--wind`` spec. Each bad value is a
:class:`UsageError` (exit status 2) that names the option, before any plant starts."""

from __future__ import annotations

from . import UsageError
from ..airframe import AirframeError, load_airframe
from ..missions.loader import GainOverrideError, MissionError, load_mission, override_gains
from ..missions.wind_spec import WindSpecError, check_wind_spec


def parse_plant_sets(items: list[str]) -> dict:
    """``--plant-set NAME=VALUE`` items → {NAME: VALUE} (text, stripped). Only the form is checked here: the plant
    judges names and values, and refuses a bad one at start with exit status 2."""
    out = {}
    for item in items:
        if "=" not in item:
            raise UsageError(f"--plant-set {item!r}: expected NAME=VALUE")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def check_wind_option(text: str) -> str:
    """``--wind SPEC``: the plant's wind grammar (simspec), checked before the plant starts."""
    try:
        return check_wind_spec(text)
    except WindSpecError as exc:
        raise UsageError(f"--wind {text!r}: {exc}") from None


def load_with_gains(name: str, gains: list[str], sil: bool = False, connect: str | None = None):
    """The mission named on the command line, with its ``--gain`` overrides applied (UsageError if either is bad,
    or, with ``sil``, if the embedded SIL has no plant model of the mission's airframe). More outputs than
    SET_ACTUATOR_CONTROL_TARGET's 8 are refused for MAVLink only: over DDS (``connect`` a dds:// URL) they go to
    ActuatorMotors (12) + ActuatorServos, checked when the link is made."""
    from ..link.factory import max_outputs
    from ..runner.sil import sil_airframes

    try:
        mission = load_mission(name)
        airframe = load_airframe(mission.airframe_file or mission.airframe)
        mission = override_gains(mission, gains)
    except (MissionError, AirframeError) as exc:
        raise UsageError(str(exc)) from None
    except GainOverrideError as exc:
        raise UsageError(f"--gain {exc}") from None
    n_max = max_outputs(connect)
    if n_max is not None and len(airframe.outputs) > n_max:
        raise UsageError(f"{mission.path}: mission.airframe: the {airframe.name!r} has {len(airframe.outputs)} "
                         f"outputs, but SET_ACTUATOR_CONTROL_TARGET carries {n_max} (one control group; "
                         "sending several groups is not supported); PX4 v1.15+ over DDS takes it: "
                         "--connect dds://DOMAIN")
    if sil and airframe.name not in sil_airframes():
        raise UsageError(f"{mission.path}: mission.airframe: the embedded SIL has no plant model of the "
                         f"{airframe.name!r} (it has: {', '.join(sil_airframes())}); fly it against a vehicle "
                         "or PX4 SITL with --connect URL")
    return mission, airframe
