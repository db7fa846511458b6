"""DDS topic names of PX4's uXRCE-DDS bridge.

PX4 builds the name in ``generate_topic_name`` (src/modules/uxrce_dds_client/utilities.hpp,
v1.16+): ``rt/`` + optional ``<namespace>/`` + ``fmu/in|out/<name>`` + ``_v<N>`` when the
message's MESSAGE_VERSION N is not 0 (v1.15 has no suffix: no MESSAGE_VERSION). The namespace is
``uxrce_dds_client start -n NS`` or ``UXRCE_DDS_NS_IDX`` = N -> ``uav_N`` (0 … 9999; -1 = none;
module.yaml). ``rt/`` is the ROS 2 prefix for topics.
"""
import re
from dataclasses import dataclass

from px4dds.types.sets import IN, OUT, MessageSet, TopicSpec

_NAMESPACE_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")
_TOPIC_RE = re.compile(r"^rt/(?:(?P<ns>.+)/)?fmu/(?P<dir>in|out)/(?P<base>[a-z0-9_]+?)"
                       r"(?:_v(?P<ver>[1-9][0-9]*))?$")


class TopicNameError(ValueError):
    """A namespace or topic name PX4 could not have produced (names the value)."""


def check_namespace(namespace: str | None) -> str | None:
    """Return the namespace without surrounding slashes, or None for none; raise if invalid."""
    if namespace is None or namespace.strip("/") == "":
        return None
    ns = namespace.strip("/")
    if not _NAMESPACE_RE.match(ns):
        raise TopicNameError(f"DDS namespace {namespace!r}: use letters, digits and '_' "
                             "(segments separated by '/', each starting with a letter)")
    return ns


def namespace_for_index(index: int) -> str | None:
    """PX4's UXRCE_DDS_NS_IDX: -1 -> no namespace, 0 … 9999 -> 'uav_<index>'."""
    if isinstance(index, bool) or not isinstance(index, int) or not -1 <= index <= 9999:
        raise TopicNameError(f"UXRCE_DDS_NS_IDX {index!r}: need -1 … 9999")
    return None if index < 0 else f"uav_{index}"


def topic_name(base: str, direction: str, version: int = 0, namespace: str | None = None) -> str:
    """Full DDS topic name, e.g. topic_name('vehicle_status', 'out', 1, 'uav_1')
    == 'rt/uav_1/fmu/out/vehicle_status_v1'."""
    if direction not in (IN, OUT):
        raise TopicNameError(f"topic direction {direction!r}: need 'in' or 'out'")
    if version < 0:
        raise TopicNameError(f"message version {version} of {base!r} is negative")
    ns = check_namespace(namespace)
    suffix = f"_v{version}" if version else ""
    prefix = f"rt/{ns}/" if ns else "rt/"
    return f"{prefix}fmu/{direction}/{base}{suffix}"


def spec_topic_name(spec: TopicSpec, namespace: str | None = None) -> str:
    """Full DDS topic name of one TopicSpec of a message set."""
    return topic_name(spec.key, spec.direction, spec.version, namespace)


def set_topic_names(message_set: MessageSet, namespace: str | None = None) -> dict[str, str]:
    """Base name -> full DDS topic name for every topic of a message set."""
    return {key: spec_topic_name(spec, namespace) for key, spec in message_set.topics.items()}


@dataclass(frozen=True)
class ParsedTopic:
    """The parts of a PX4 bridge topic name."""

    namespace: str | None
    direction: str
    base: str
    version: int


def parse_topic_name(name: str) -> ParsedTopic | None:
    """Split 'rt/[ns/]fmu/<dir>/<base>[_vN]'; None if the name is not a PX4 bridge topic."""
    match = _TOPIC_RE.match(name)
    if match is None:
        return None
    return ParsedTopic(match["ns"], match["dir"], match["base"], int(match["ver"] or 0))
