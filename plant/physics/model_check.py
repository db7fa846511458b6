"""Validate a JSBSim model BEFORE JSBSim loads it, so a bad file is a clear ``PlantModelError``
naming the file (and line/element), never a dead process or a half-initialised FDM.

JSBSim (FGXMLElement) terminates or throws on: malformed XML, unit strings it does not know or
cannot convert to the unit the element needs, non-numeric data, missing referenced files,
undefined properties in functions (at run time). The checks here mirror those rules: the unit
strings and the conversions JSBSim knows are those of its converter table (FGXMLElement.cpp),
the function operations those of FGFunction. Also checked: the plant's own contract, the
channel ``px4_outputs`` (component i named ``MotorN``/``ServoN`` reading ``hil/control[i]``).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path


class PlantModelError(Exception):
    """A JSBSim model file is missing, malformed or inconsistent. ``file`` names it."""

    def __init__(self, file: str | Path, message: str) -> None:
        self.file = str(file)
        self.message = message
        super().__init__(f"{self.file}: {message}")


_LENGTH_M = {"M": 1.0, "FT": 0.3048, "IN": 0.0254, "CM": 0.01, "KM": 1000.0}
KNOWN_UNITS = frozenset({
    "M", "FT", "CM", "KM", "IN", "M2", "FT2", "CM2", "IN2", "IN3", "CC", "FT3", "M3", "LTR",
    "LBS", "KG", "SLUG", "SLUG*FT2", "KG*M2", "RAD", "DEG", "RAD/SEC", "DEG/SEC", "LBS/FT", "N/M",
    "LBS/FT/SEC", "N/M/SEC", "LBS/FT2/SEC2", "N/M2/SEC2", "WATTS", "HP", "N", "KTS", "FT/SEC",
    "M/S", "M/SEC", "FT/S", "KM/SEC", "FT*LBS", "N*M", "M4*SEC/KG", "FT4*SEC/SLUG", "INHG", "PSF",
    "ATM", "PSI", "PA", "LBS/FT2", "N/M2", "KG/MIN", "LBS/MIN", "N/SEC", "LBS/SEC", "LBS/HP*HR",
    "KG/KW*HR", "KG/L", "LBS/GAL"})
# element -> units JSBSim can convert to the unit that element is read in
_EXPECTED_UNITS = {
    "location": {"M", "FT", "IN"}, "direction": {"M", "FT", "IN"},
    "wingarea": {"M2", "FT2", "CM2", "IN2"}, "htailarea": {"M2", "FT2", "CM2", "IN2"},
    "vtailarea": {"M2", "FT2", "CM2", "IN2"},
    "wingspan": set(_LENGTH_M), "chord": set(_LENGTH_M), "htailarm": set(_LENGTH_M),
    "vtailarm": set(_LENGTH_M),
    "emptywt": {"LBS", "KG"}, "weight": {"LBS", "KG"},
    "ixx": {"SLUG*FT2", "KG*M2"}, "iyy": {"SLUG*FT2", "KG*M2"}, "izz": {"SLUG*FT2", "KG*M2"},
    "ixy": {"SLUG*FT2", "KG*M2"}, "ixz": {"SLUG*FT2", "KG*M2"}, "iyz": {"SLUG*FT2", "KG*M2"},
    "spring_coeff": {"LBS/FT", "N/M"},
    "damping_coeff": {"LBS/FT/SEC", "N/M/SEC", "LBS/FT2/SEC2", "N/M2/SEC2"},
    "damping_coeff_rebound": {"LBS/FT/SEC", "N/M/SEC", "LBS/FT2/SEC2", "N/M2/SEC2"},
    "max_steer": {"DEG", "RAD"},
}
_NUMERIC = {"x", "y", "z", "emptywt", "weight", "ixx", "iyy", "izz", "ixy", "ixz", "iyz", "wingarea",
            "wingspan", "chord", "htailarea", "htailarm", "vtailarea", "vtailarm", "spring_coeff",
            "damping_coeff", "damping_coeff_rebound", "static_friction", "dynamic_friction",
            "rolling_friction", "max_steer", "value", "gain"}
FUNCTION_OPS = frozenset({
    "property", "p", "value", "v", "table", "t", "tableData", "independentVar", "description",
    "documentation", "sum", "difference", "product", "quotient", "pow", "sqrt", "toradians",
    "todegrees", "exp", "log2", "ln", "log10", "sign", "abs", "sin", "cos", "tan", "asin", "acos",
    "atan", "atan2", "floor", "ceil", "fmod", "min", "max", "avg", "fraction", "integer", "mod",
    "random", "urandom", "pi", "lt", "le", "ge", "gt", "eq", "nq", "and", "or", "not", "ifthen",
    "switch", "interpolate1d", "rotation_alpha_local", "rotation_beta_local",
    "rotation_gamma_local", "rotation_bf_to_wf", "rotation_wf_to_bf"})
_REQUIRED = ("metrics", "mass_balance", "ground_reactions", "aerodynamics")
_OUTPUT_NAME = re.compile(r"^(Motor|Servo)([1-9][0-9]*)$")
_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def length_to_m(unit: str) -> float:
    return _LENGTH_M[unit.upper()]


@dataclass
class ModelInfo:
    name: str
    root: Path
    aircraft_file: Path
    files: list[Path] = field(default_factory=list)
    outputs: tuple[str, ...] = ()
    properties_used: dict[str, Path] = field(default_factory=dict)   # property -> first file using it
    contacts_body_m: list[tuple[float, float, float]] = field(default_factory=list)
    defaults: dict[str, float] = field(default_factory=dict)

    @property
    def output_kinds(self) -> tuple[str, ...]:
        return tuple("motor" if n.startswith("Motor") else "servo" for n in self.outputs)


def _parse(path: Path) -> ET.Element:
    if not path.is_file():
        raise PlantModelError(path, "file not found")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as e:
        raise PlantModelError(path, f"malformed XML: {e}") from None


def _is_number(text: str | None) -> bool:
    return text is not None and bool(_NUMBER.match(text.strip()))


def _check_tree(path: Path, el: ET.Element, info: ModelInfo) -> None:
    for node in el.iter():
        tag = node.tag if isinstance(node.tag, str) else ""
        unit = node.get("unit")
        if unit is not None:
            if unit not in KNOWN_UNITS:
                raise PlantModelError(path, f"<{tag}> unit {unit!r} is not a JSBSim unit")
            allowed = _EXPECTED_UNITS.get(tag)
            if allowed is not None and unit not in allowed:
                raise PlantModelError(path, f"<{tag}> unit {unit!r} cannot be converted "
                                            f"(JSBSim accepts {sorted(allowed)})")
        if tag in _NUMERIC and len(node) == 0 and not _is_number(node.text):
            raise PlantModelError(path, f"<{tag}> must hold a number, not {node.text!r}")
        if tag == "function":
            for sub in node.iter():
                if isinstance(sub.tag, str) and sub is not node and sub.tag not in FUNCTION_OPS:
                    raise PlantModelError(path, f"unknown function operation <{sub.tag}> in "
                                                f"function {node.get('name') or ''!r}")
        if tag == "tableData":
            _check_table(path, node)
        if tag in ("property", "independentVar", "input", "min", "max") and node.text \
                and len(node) == 0 and not _is_number(node.text):
            name = node.text.strip().lstrip("-")
            if tag == "property" and node.get("value") is not None:
                if not _is_number(node.get("value")):
                    raise PlantModelError(path, f"<property value=...> of {name!r} is not a number")
                info.defaults[name] = float(node.get("value"))
            else:
                info.properties_used.setdefault(name, path)


def _check_table(path: Path, node: ET.Element) -> None:
    rows = [r.split() for r in (node.text or "").strip().splitlines() if r.strip()]
    if not rows:
        raise PlantModelError(path, "empty <tableData>")
    for r in rows:
        if not all(_is_number(v) for v in r):
            raise PlantModelError(path, f"non-numeric <tableData> row {' '.join(r)!r}")
    body = rows if len(rows[0]) == 2 and all(len(r) == 2 for r in rows) else rows[1:]
    width = len(body[0]) if body else 0
    if any(len(r) != width for r in body):
        raise PlantModelError(path, "<tableData> rows have different lengths")
    keys = [float(r[0]) for r in body]
    if any(b <= a for a, b in zip(keys, keys[1:])):
        raise PlantModelError(path, "<tableData> breakpoints must increase strictly")


def _resolve_system(root: Path, aircraft_dir: Path, ref: str) -> Path:
    name = ref if ref.endswith(".xml") else ref + ".xml"
    for cand in (aircraft_dir / name, aircraft_dir / "Systems" / name, root / "systems" / name):
        if cand.is_file():
            return cand
    raise PlantModelError(aircraft_dir / f"{aircraft_dir.name}.xml",
                          f"<system file={ref!r}>: not found in {aircraft_dir}, {aircraft_dir / 'Systems'} "
                          f"or {root / 'systems'}")


def _outputs(channels: list[tuple[Path, ET.Element]], aircraft_file: Path) -> tuple[str, ...]:
    found = [(p, c) for p, c in channels if c.get("name") == "px4_outputs"]
    if len(found) != 1:
        raise PlantModelError(aircraft_file, f"expected one channel 'px4_outputs', found {len(found)}")
    path, chan = found[0]
    names = []
    for i, comp in enumerate(c for c in chan if isinstance(c.tag, str)):
        name = comp.get("name", "")
        if not _OUTPUT_NAME.match(name):
            raise PlantModelError(path, f"px4_outputs component {i} is named {name!r}, not MotorN/ServoN")
        reads = {p.text.strip() for p in comp.iter("property") if p.text and "hil/control[" in p.text}
        if reads != {f"hil/control[{i}]"}:
            raise PlantModelError(path, f"px4_outputs component {name!r} (output {i}) must read "
                                        f"hil/control[{i}], reads {sorted(reads)}")
        names.append(name)
    if len(set(names)) != len(names) or not names:
        raise PlantModelError(path, f"px4_outputs names must be unique and non-empty: {names}")
    return tuple(names)


def _triplet_m(loc: ET.Element | None) -> tuple[float, float, float]:
    if loc is None:
        return (0.0, 0.0, 0.0)
    k = length_to_m(loc.get("unit", "IN"))
    return tuple(float(loc.find(a).text) * k if loc.find(a) is not None else 0.0 for a in "xyz")


def validate_model(root: str | Path, name: str) -> ModelInfo:
    """Check ``root/aircraft/name/name.xml`` and every file it references. Raises PlantModelError."""
    root = Path(root)
    aircraft_dir = root / "aircraft" / name
    afile = aircraft_dir / f"{name}.xml"
    top = _parse(afile)
    if top.tag != "fdm_config":
        raise PlantModelError(afile, f"root element is <{top.tag}>, not <fdm_config>")
    info = ModelInfo(name=name, root=root, aircraft_file=afile, files=[afile])
    for req in _REQUIRED:
        if top.find(req) is None:
            raise PlantModelError(afile, f"missing required element <{req}>")
    if top.find("aerodynamics").find("axis") is None:
        raise PlantModelError(afile, "<aerodynamics> needs at least one <axis>")
    for sect in top:
        f = sect.get("file") if isinstance(sect.tag, str) else None
        if f and sect.tag != "system":
            raise PlantModelError(afile, f"<{sect.tag} file={f!r}>: only <system> files are supported")
    _check_tree(afile, top, info)
    channels = [(afile, c) for c in top.iter("channel")]
    for ref in (s.get("file") for s in top.findall("system") if s.get("file")):
        spath = _resolve_system(root, aircraft_dir, ref)
        sroot = _parse(spath)
        if sroot.tag != "system":
            raise PlantModelError(spath, f"root element is <{sroot.tag}>, not <system>")
        _check_tree(spath, sroot, info)
        info.files.append(spath)
        channels += [(spath, c) for c in sroot.iter("channel")]
    info.outputs = _outputs(channels, afile)
    cg = _triplet_m(next((el for el in top.find("mass_balance").findall("location")
                          if el.get("name") == "CG"), None))
    for c in top.find("ground_reactions").iter("contact"):
        loc = c.find("location")
        if loc is None:
            raise PlantModelError(afile, f"contact {c.get('name')!r} has no <location>")
        x, y, z = _triplet_m(loc)
        info.contacts_body_m.append((cg[0] - x, y - cg[1], cg[2] - z))  # structural -> body FRD
    if not info.contacts_body_m:
        raise PlantModelError(afile, "<ground_reactions> has no <contact>")
    return info


def check_properties(fdm, info: ModelInfo) -> None:
    """After loading: every property the model's functions read must exist (JSBSim would
    otherwise raise at the first step)."""
    pm = fdm.get_property_manager()
    missing = sorted(p for p in info.properties_used if not pm.hasNode(p))
    if missing:
        raise PlantModelError(info.properties_used[missing[0]], f"undefined properties used: {', '.join(missing)}")
