"""Before arming a vehicle (``fly --connect``): who confirms it, whether the mission can start where the vehicle
is, and which of the gains flown fall outside Sect. 3.4's stability conditions."""

from __future__ import annotations

import sys
import time

from ..airframe import Airframe
from ..missions.loader import Mission


def confirm_arming(link, url: str, mission: Mission, yes: bool) -> bool:
    """Whether arming the vehicle at ``url`` was confirmed: by ``--yes``, or by "y" at the terminal (the link's
    keep-alive runs while it asks). Without a terminal there is nobody to ask: no."""
    if yes:
        return True
    if not sys.stdin or not sys.stdin.isatty():
        print("unicontrol: refusing to arm a real vehicle without confirmation (no terminal); use --yes",
              file=sys.stderr)
        return False
    with link.keepalive():
        answer = input(f"Arm {link.vehicle} at {url} and fly {mission.name}? [y/N] ")
    return answer.strip().lower() in ("y", "yes")


class NotConfirmed(Exception):
    """``--connect`` without ``--yes``: nobody confirmed arming (the answer was no, or there is no terminal)."""


class StartConditionError(Exception):
    """``--connect``: the mission begins in the air but the vehicle reports it is on the ground. Nothing is armed;
    exit status 2."""


LANDED_STATE_WAIT_S = 1.5  # EXTENDED_SYS_STATE is requested at 2 Hz


def check_start_condition(link, m: Mission, url: str) -> None:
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


def gain_warnings(m: Mission, af: Airframe) -> list[str]:
    """Sect. 3.4's stability conditions that the gains flown (the mission's, and each segment's own set) do not
    meet, one line each. The position condition is sufficient, not necessary (control/gains_check.py): a
    warning, not a refusal."""
    from ..control.gains_check import check_conditions

    base = af.gains.with_values(**m.gains)
    sets = [("the mission", base)] + [(f"segment {s.name}", base.with_values(**s.gains)) for s in m.segments if s.gains]
    return [f"{where}: Sect. 3.4 {c.name} condition {c.expression} does not hold (value {c.value:.4g}, limit {c.limit:.4g})"
            for where, g in sets for c in check_conditions(af, g) if not c.holds]
