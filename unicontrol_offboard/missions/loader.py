"""Mission files (``missions/*.toml``): loading and validation.

A mission names its airframe, gain overrides, SIL plant options and a sequence of segments (see
``segments.py`` for the kinds) and the criteria it must meet. Errors raise :class:`MissionError`
naming the file and the key (or the line, for TOML syntax errors).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

from unicontrol_data import missions_dir

from ..airframe import AirframeError, load_airframe
from .segments import ROLL_OUT_SIGNS, SEGMENT_KINDS, SEGMENT_OPTIONAL, Segment
from .wind_spec import WindSpecError, check_wind_spec

MISSIONS_DIR = missions_dir()  # the bundled missions (unicontrol_data)
GAIN_KEYS = ("K_pp", "K_pd", "K_ap", "K_ad", "K_v", "K_hp", "K_hi", "mu", "K_pi", "position_integral_limit_m_s")
COMPARATORS = ("max", "min")


class MissionError(ValueError):
    def __init__(self, path, key: str, problem: str):
        self.path, self.key, self.problem = str(path), key, problem
        super().__init__(f"{path}: {key}: {problem}")


@dataclass(frozen=True)
class Criterion:
    metric: str  # dotted path into the metrics dict, e.g. "max_euler_error_deg.pitch"
    limit: float
    comparator: str  # "max": value <= limit; "min": value >= limit
    name: str

    def check(self, value: float) -> bool:
        if value is None or not math.isfinite(value):
            return False
        return value <= self.limit if self.comparator == "max" else value >= self.limit


@dataclass(frozen=True)
class SilOptions:
    seed: int = 1
    wind: str = "none"
    initial: str = "ground"
    sensor_noise: bool = True
    physics_hz: float = 1000.0
    plant_set: dict = field(default_factory=dict)


@dataclass
class Mission:
    name: str
    airframe: str
    description: str
    control_rate_hz: float
    state_timeout_s: float
    gains: dict
    sil: SilOptions
    segments: list[Segment]
    criteria: list[Criterion]
    path: str
    airframe_file: str = ""  # the airframe file flown (bundled, or a path given in the mission, made absolute)

    @property
    def starts_in_the_air(self) -> bool:
        """Whether the mission begins airborne: its SIL plant starts in the air (``initial = "air:…"``) and its
        first segment is not a takeoff. Flown with ``--connect``, the vehicle must then already be flying."""
        first = self.segments[0].kind if self.segments else None
        return self.sil.initial.strip().lower().startswith("air") and first != "takeoff"


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _gains(d, path, key) -> dict:
    if not isinstance(d, dict):
        raise MissionError(path, key, "expected a table of gains")
    out = {}
    for k, v in d.items():
        if k not in GAIN_KEYS:
            raise MissionError(path, f"{key}.{k}", f"unknown gain (known: {', '.join(GAIN_KEYS)})")
        ok = _num(v) or (k in ("K_ap", "K_ad") and isinstance(v, list) and len(v) == 3 and all(map(_num, v)))
        if not ok:
            raise MissionError(path, f"{key}.{k}", "expected a number" + (" or 3 numbers" if k in ("K_ap", "K_ad") else ""))
        if not all(math.isfinite(x) and x >= 0.0 for x in (v if isinstance(v, list) else [v])):
            raise MissionError(path, f"{key}.{k}", "must be finite and not negative (a negative gain inverts the feedback)")
        out[k] = v
    return out


class GainOverrideError(ValueError):
    """A command-line gain override that names no gain, no segment, or has a bad value (message names it)."""


def parse_gain_value(name: str, text: str, known=GAIN_KEYS):
    """``NAME``, ``VALUE`` text → a gain value: a number, or for K_ap / K_ad one number or three comma-separated
    numbers (a diagonal). Finite and not negative. Raises :class:`GainOverrideError`."""
    if name not in known:
        raise GainOverrideError(f"{name}: unknown gain (known: {', '.join(known)})")
    try:
        nums = [float(v) for v in text.strip().strip("[]() ").split(",")]
    except ValueError:
        raise GainOverrideError(f"{name}={text}: not a number") from None
    if not all(math.isfinite(x) and x >= 0.0 for x in nums):
        raise GainOverrideError(f"{name}={text}: must be finite and not negative")
    if len(nums) == 1:
        return nums[0]
    if len(nums) == 3 and name in ("K_ap", "K_ad"):
        return nums
    raise GainOverrideError(f"{name}={text}: expected one value" + (" or three" if name in ("K_ap", "K_ad") else ""))


def split_gain_item(item: str) -> tuple[str | None, str, str]:
    """A ``--gain`` item ``[SEGMENT:]NAME=VALUE`` → (segment name or None, gain name, value text), stripped.
    Raises :class:`GainOverrideError` without ``=``."""
    lhs, eq, text = item.partition("=")
    if not eq:
        raise GainOverrideError(f"{item!r}: expected NAME=VALUE or SEGMENT:NAME=VALUE")
    seg, colon, name = lhs.strip().rpartition(":")
    return (seg.strip() if colon else None), name.strip(), text


def override_gains(mission: "Mission", items: list[str]) -> "Mission":
    """The mission with command-line gain overrides applied (``fly`` / ``sweep --gain``), each item
    ``NAME=VALUE`` or ``SEGMENT:NAME=VALUE``:

    * ``NAME=VALUE`` sets the gain for the whole flight: the mission's ``[gains]`` and every segment that
      overrides that gain itself (so ``--gain K_pp=0.3`` is what flies everywhere);
    * ``SEGMENT:NAME=VALUE`` sets it for the segments of that name only (after the mission-wide items).

    Returns a new Mission (the loaded one is not changed); raises :class:`GainOverrideError`."""
    whole: dict = {}
    per_segment: list[tuple[str, str, object]] = []
    names = [s.name for s in mission.segments]
    for item in items:
        seg, name, text = split_gain_item(item)
        value = parse_gain_value(name, text)
        if seg is not None:
            if seg not in names:
                raise GainOverrideError(f"{item!r}: mission {mission.name} has no segment {seg!r} "
                                        f"(segments: {', '.join(names)})")
            per_segment.append((seg, name, value))
        else:
            whole[name] = value
    segments = []
    for s in mission.segments:
        g = {k: v for k, v in s.gains.items() if k not in whole}
        g.update({name: value for seg, name, value in per_segment if seg == s.name})
        segments.append(replace(s, gains=g) if g != s.gains else s)
    return replace(mission, gains={**mission.gains, **whole}, segments=segments)


def shipped_missions(directory: Path = MISSIONS_DIR) -> list[Path]:
    """The mission files in ``directory`` (default: the bundled missions), by name."""
    return sorted(p for p in directory.glob("*.toml") if p.is_file())


def local_missions(directory: Path | None = None) -> list[Path]:
    """The mission files in ``directory`` (default: the current folder): ``*.toml`` files with a ``[mission]``
    table (a pyproject.toml or an airframe file beside them is not a mission). A file that does not parse as
    TOML but names itself a mission is kept, so that its error is shown."""
    folder = Path.cwd() if directory is None else directory
    found = []
    for p in sorted(folder.glob("*.toml")):
        try:
            text = p.read_text(encoding="utf-8", errors="replace")[:MAX_MISSION_BYTES]
        except OSError:
            continue
        if "[mission]" in text:
            found.append(p)
    return found


def find_mission(name_or_path: str | Path) -> Path:
    """The file a mission argument names: a path (it ends in ``.toml`` or has a folder), else ``NAME.toml`` in the
    current folder if there is one, else the bundled mission of that name. Raises :class:`MissionError`."""
    text = str(name_or_path)
    p = Path(text)
    if p.suffix == ".toml" or len(p.parts) > 1:
        if not p.is_file():
            raise MissionError(p, "<file>", "no such mission file")
        return p
    here = Path.cwd() / f"{text}.toml"
    if here.is_file():
        return here
    bundled = MISSIONS_DIR / f"{text}.toml"
    if not bundled.is_file():
        known = ", ".join(m.stem for m in shipped_missions())
        raise MissionError(text, "<file>", f"no such mission (bundled missions: {known}; or give a .toml path)")
    return bundled


def _airframe_ref(value: str, mission_path: Path) -> str | Path:
    """A mission's ``airframe``: a bundled airframe's name, or a ``.toml`` path relative to the mission file."""
    if value.endswith(".toml") or "/" in value:
        ref = Path(value)
        return ref if ref.is_absolute() else (mission_path.parent / ref).resolve()
    return value


MAX_MISSION_BYTES = 1 << 20  # a mission file is a few kB; a larger file is refused before it is parsed


def load_mission(name_or_path: str | Path) -> Mission:
    """A mission by name (``NAME.toml`` here, else the bundled one) or path (:func:`find_mission`), validated: each
    section by its own function below, in the order of the arguments (the first error is the one raised). Raises
    :class:`MissionError` naming the file and the key."""
    p, data = _read(name_or_path)
    for k in data:
        if k not in ("mission", "gains", "sil", "segment", "criterion"):
            raise MissionError(p, k, "unknown key")
    m, af = _mission_table(p, data)
    return Mission(name=m["name"], airframe=af.name, description=str(m.get("description", "")),
                   control_rate_hz=_number_in(p, m, "control_rate_hz", 200.0, 10.0, 1000.0),
                   state_timeout_s=_number_in(p, m, "state_timeout_s", 0.1, 0.005, 10.0),
                   sil=_sil_options(p, data.get("sil", {})), segments=_segments(p, data.get("segment")),
                   criteria=_criteria(p, data.get("criterion", [])), gains=_gains(data.get("gains", {}), p, "gains"),
                   path=str(p), airframe_file=af.source_path)


def _read(name_or_path: str | Path) -> tuple[Path, dict]:
    """The mission file's path and its TOML tables."""
    p = find_mission(name_or_path)
    if p.stat().st_size > MAX_MISSION_BYTES:
        raise MissionError(p, "<file>", f"{p.stat().st_size} bytes: larger than a mission file can be "
                                        f"({MAX_MISSION_BYTES} bytes at most)")
    try:
        return p, tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise MissionError(p, "<syntax>", str(exc)) from None
    except UnicodeDecodeError as exc:
        raise MissionError(p, "<file>", f"not UTF-8 text ({exc.reason})") from None


def _mission_table(p: Path, data: dict):
    """The ``[mission]`` table and the airframe it names (loaded: a bad airframe is this mission's error)."""
    m = data.get("mission")
    if not isinstance(m, dict):
        raise MissionError(p, "mission", "missing [mission] table")
    for k in m:
        if k not in ("name", "airframe", "description", "control_rate_hz", "state_timeout_s"):
            raise MissionError(p, f"mission.{k}", "unknown key")
    for k in ("name", "airframe"):
        if not isinstance(m.get(k), str):
            raise MissionError(p, f"mission.{k}", "missing or not a string")
    try:
        return m, load_airframe(_airframe_ref(m["airframe"], p))
    except AirframeError as exc:
        raise MissionError(p, "mission.airframe", str(exc)) from None


def _number_in(p: Path, m: dict, k: str, default: float, lo: float, hi: float) -> float:
    v = m.get(k, default)
    if not _num(v) or not lo <= v <= hi:
        raise MissionError(p, f"mission.{k}", f"expected a number in [{lo:g}, {hi:g}]")
    return float(v)


SIL_TYPES = {"seed": int, "wind": str, "initial": str, "sensor_noise": bool, "physics_hz": (int, float),
             "plant_set": dict}


def _sil_options(p: Path, sil_d) -> SilOptions:
    """``[sil]``: the embedded plant's options; the wind spec is checked with the plant's own grammar (simspec),
    so a typo is refused here, not by a plant that exits at start."""
    if not isinstance(sil_d, dict):
        raise MissionError(p, "sil", "expected a table")
    sil_kw = {}
    for k, v in sil_d.items():
        typ = SIL_TYPES.get(k)
        if typ is None:
            raise MissionError(p, f"sil.{k}", "unknown key")
        if not isinstance(v, typ) or (typ is int and isinstance(v, bool)):
            raise MissionError(p, f"sil.{k}", f"wrong type {type(v).__name__}")
        sil_kw[k] = float(v) if k == "physics_hz" else v
    if "wind" in sil_kw:
        try:
            check_wind_spec(sil_kw["wind"])
        except WindSpecError as exc:
            raise MissionError(p, "sil.wind", str(exc)) from None
    return SilOptions(**sil_kw)


SEGMENT_COMMON = ("kind", "name", "maneuver", "position_control", "gains")  # keys every segment kind may have


def _segments(p: Path, segs_d) -> list[Segment]:
    """``[[segment]]``: at least one, and at least one marked ``maneuver = true`` (the metrics window)."""
    if not isinstance(segs_d, list) or not segs_d:
        raise MissionError(p, "segment", "a mission needs at least one [[segment]]")
    segments = [_segment(p, f"segment[{i}]", s) for i, s in enumerate(segs_d)]
    if not any(s.maneuver for s in segments):
        raise MissionError(p, "segment", "no segment is marked maneuver = true (the metrics window)")
    return segments


def _segment(p: Path, key: str, s) -> Segment:
    if not isinstance(s, dict):
        raise MissionError(p, key, "expected a table")
    kind = s.get("kind")
    if not isinstance(kind, str) or kind not in SEGMENT_KINDS:
        raise MissionError(p, f"{key}.kind", f"expected one of {', '.join(SEGMENT_KINDS)}")
    allowed = set(SEGMENT_KINDS[kind]) | set(SEGMENT_OPTIONAL[kind]) | set(SEGMENT_COMMON)
    for k in s:
        if k not in allowed:
            raise MissionError(p, f"{key}.{k}", f"unknown key for a {kind} segment")
    for k in SEGMENT_KINDS[kind]:
        if k not in s:
            raise MissionError(p, f"{key}.{k}", "missing")
    params = {k: _segment_param(p, f"{key}.{k}", k, v) for k, v in s.items() if k not in SEGMENT_COMMON}
    for k in ("maneuver", "position_control"):
        if k in s and not isinstance(s[k], bool):
            raise MissionError(p, f"{key}.{k}", "expected true or false")
    if kind == "rolling_flip" and not (params["max_rate_deg_s"] > 0 and params["acceleration_deg_s2"] > 0):
        raise MissionError(p, f"{key}.max_rate_deg_s", "rates must be positive")
    return Segment(kind=kind, name=str(s.get("name", kind)), params=params,
                   position_control=s.get("position_control", True), maneuver=s.get("maneuver", False),
                   gains=_gains(s.get("gains", {}), p, f"{key}.gains"))


def _segment_param(p: Path, key: str, k: str, v):
    """One parameter of a segment, checked by its name: the few that are not plain numbers, then the units that
    cannot be negative (durations, distances, speeds, rates)."""
    if k == "position_m":
        if not (isinstance(v, list) and len(v) == 3 and all(map(_num, v))):
            raise MissionError(p, key, "expected 3 numbers (NED, m)")
    elif k == "origin":
        if not isinstance(v, str) or v not in ("start", "previous"):
            raise MissionError(p, key, "expected \"start\" or \"previous\"")
    elif k == "roll_out_direction":
        if not isinstance(v, str) or v not in ROLL_OUT_SIGNS:
            raise MissionError(p, key, "expected " + " or ".join(f'"{d}"' for d in ROLL_OUT_SIGNS))
    elif k == "roll_out_lead_deg" and not (_num(v) and 0.0 < v < 180.0):
        raise MissionError(p, key, "expected a number of degrees in (0, 180)")
    elif not _num(v) or not math.isfinite(v):
        raise MissionError(p, key, "expected a number")
    elif k.endswith(("_s", "_m", "rate_deg_s", "s2", "_m_s")) and k not in ("roll_rate_deg_s",) and v < 0:
        raise MissionError(p, key, "must not be negative")
    return v


def _criteria(p: Path, crits_d) -> list[Criterion]:
    """``[[criterion]]``: a metric and exactly one limit, ``max = N`` or ``min = N``."""
    if not isinstance(crits_d, list):
        raise MissionError(p, "criterion", "expected [[criterion]] tables")
    crits = []
    for i, c in enumerate(crits_d):
        key = f"criterion[{i}]"
        if not isinstance(c, dict) or not isinstance(c.get("metric"), str):
            raise MissionError(p, f"{key}.metric", "missing or not a string")
        comps = [k for k in COMPARATORS if k in c]
        if len(comps) != 1 or not _num(c[comps[0]]):
            raise MissionError(p, key, "needs exactly one of max = N or min = N")
        for k in c:
            if k not in ("metric", "max", "min", "name"):
                raise MissionError(p, f"{key}.{k}", "unknown key")
        crits.append(Criterion(c["metric"], float(c[comps[0]]), comps[0], str(c.get("name", c["metric"]))))
    return crits
