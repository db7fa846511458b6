"""Choose a PX4 message set from a version string, and tell which set a vehicle speaks.

parse_px4_version: "1.15", "v1.15.4", "1.16", "1.17", "1.18", "main" -> MessageSet ("main" maps
to the 1.18 set, as it stood when release/1.18 branched; a newer main is caught by detection).
"1.14" parses to the unsupported marker set; callers refuse it with its reason.

detect_message_set: from the topic names and type names a vehicle publishes (fmu/out) and
subscribes (fmu/in), as seen through DCPSPublication / DCPSSubscription (px4dds.discovery):
the VehicleStatus topic suffix gives the release (none: v1.15 or v1.14, _v1: v1.16/v1.17,
_v4: release/1.18), the presence of an fmu/in/actuator_motors reader separates v1.15 from
v1.14, and every topic of the chosen set is checked for name and type.
"""
import re
from dataclasses import dataclass, field
from typing import Iterable

from px4dds.topics import check_namespace, parse_topic_name, spec_topic_name
from px4dds.types.messages import dds_type_name
from px4dds.types.sets import MESSAGE_SETS, MessageSet

DEFAULT_PX4 = "1.16"  # newest stable release line (v1.16 / v1.17 message set)
_VERSION_RE = re.compile(r"^v?(\d+)\.(\d+)(?:\.\d+)?(?:[-+].*)?$")
_STATUS_VERSION_TO_SET = {1: "1.16", 4: "1.18"}
_STATUS_VERSION_NOTE = {
    2: "VehicleStatus v2 (a PX4 between v1.16 and release/1.18: v1.17 or a main build)",
    3: "VehicleStatus v3 (a PX4 between v1.16 and release/1.18: v1.17 or a main build)",
}


class VersionError(ValueError):
    """A PX4 version string that names no known message set."""


def parse_px4_version(text: str | None) -> MessageSet:
    """'1.15' … '1.18', 'v1.16.2', 'main' or None (the default) -> MessageSet."""
    if text is None or text.strip() == "":
        return MESSAGE_SETS[DEFAULT_PX4]
    value = text.strip().lower()
    if value in ("main", "master"):
        return MESSAGE_SETS["1.18"]
    match = _VERSION_RE.match(value)
    if match is None:
        raise VersionError(f"PX4 version {text!r}: use 1.15, 1.16, 1.17, 1.18 or main")
    major, minor = int(match[1]), int(match[2])
    table = {(1, 14): "1.14", (1, 15): "1.15", (1, 16): "1.16", (1, 17): "1.16", (1, 18): "1.18"}
    if (major, minor) not in table:
        hint = "PX4 <= v1.13 flies over MAVLink" if (major, minor) < (1, 14) else "not known yet"
        raise VersionError(f"PX4 version {text!r}: no DDS message set ({hint}); "
                           "use 1.15, 1.16, 1.17, 1.18 or main")
    return MESSAGE_SETS[table[(major, minor)]]


@dataclass(frozen=True)
class Endpoint:
    """A discovered DDS endpoint: topic and type name."""

    topic: str
    type_name: str


@dataclass(frozen=True)
class Detection:
    """What a vehicle's endpoints say. message_set is None when no known set matches; problems
    lists every mismatch in words; found lists the PX4 topics seen under the namespace."""

    namespace: str | None
    message_set: MessageSet | None
    problems: tuple[str, ...] = ()
    found: tuple[str, ...] = field(default=())

    @property
    def vehicle_seen(self) -> bool:
        return bool(self.found)

    @property
    def ok(self) -> bool:
        return self.message_set is not None and self.message_set.supported and not self.problems


def _under_namespace(endpoints: Iterable[Endpoint], namespace: str | None, direction: str):
    result = {}
    for ep in endpoints:
        parsed = parse_topic_name(ep.topic)
        if parsed and parsed.namespace == namespace and parsed.direction == direction:
            result.setdefault(parsed.base, []).append((parsed.version, ep))
    return result


def _guess_set(outs, ins) -> tuple[str | None, list[str]]:
    status = outs.get("vehicle_status")
    if not status:
        return None, ["no fmu/out/vehicle_status topic: cannot tell the PX4 release"]
    versions = sorted({v for v, _ in status})
    if len(versions) > 1:
        return None, [f"vehicle_status is published in several versions {versions}: more than "
                      "one vehicle or a translation node on this namespace"]
    version = versions[0]
    if version == 0:
        return ("1.15" if "actuator_motors" in ins else "1.14"), []
    if version in _STATUS_VERSION_TO_SET:
        return _STATUS_VERSION_TO_SET[version], []
    what = _STATUS_VERSION_NOTE.get(version, f"VehicleStatus v{version} (newer than release/1.18: "
                                             "PX4 main)")
    return None, [f"the vehicle publishes {what}; no message set of this program matches"]


def _check_set(message_set: MessageSet, namespace, outs, ins) -> list[str]:
    problems = []
    for spec in message_set.topics.values():
        seen = (outs if spec.direction == "out" else ins).get(spec.key, [])
        want = spec_topic_name(spec, namespace)
        if not seen:
            if not spec.optional:
                problems.append(f"{want}: not on the domain")
            continue
        for version, ep in seen:
            if version != spec.version:
                problems.append(f"{ep.topic}: version {version}, set {message_set.name} "
                                f"expects {want}")
            elif ep.type_name != dds_type_name(spec.message):
                problems.append(f"{ep.topic}: type {ep.type_name}, expected "
                                f"{dds_type_name(spec.message)}")
    return problems


def detect_message_set(publications: Iterable[Endpoint], subscriptions: Iterable[Endpoint],
                       namespace: str | None = None) -> Detection:
    """Which message set the vehicle on `namespace` speaks, from its endpoints (pure)."""
    ns = check_namespace(namespace)
    outs = _under_namespace(publications, ns, "out")
    ins = _under_namespace(subscriptions, ns, "in")
    found = tuple(sorted(ep.topic for group in (outs, ins) for lst in group.values()
                         for _, ep in lst))
    if not found:
        return Detection(ns, None, ("no PX4 topics on this namespace",), found)
    name, problems = _guess_set(outs, ins)
    if name is None:
        return Detection(ns, None, tuple(problems), found)
    message_set = MESSAGE_SETS[name]
    problems = _check_set(message_set, ns, outs, ins)
    if not message_set.supported:
        problems.insert(0, message_set.unsupported_reason)
    return Detection(ns, message_set, tuple(problems), found)
