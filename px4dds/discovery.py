"""Find a PX4 vehicle on a DDS domain and tell which message set it speaks, or say clearly why not.

Reads Cyclone's built-in DCPSPublication / DCPSSubscription topics (remote endpoints' topic and
type names, as announced by SEDP; the Micro XRCE-DDS Agent announces PX4's writers and readers the
same way) and hands them to px4dds.version.detect_message_set.
"""
import time
from dataclasses import dataclass

from cyclonedds.builtin import (BuiltinDataReader, BuiltinTopicDcpsPublication,
                                BuiltinTopicDcpsSubscription)
from cyclonedds.domain import DomainParticipant

from px4dds.topics import check_namespace, set_topic_names
from px4dds.types.sets import MessageSet
from px4dds.version import Detection, Endpoint, detect_message_set


class VehicleLinkError(RuntimeError):
    """Base of the errors below."""


class NoVehicleError(VehicleLinkError):
    """Nothing PX4-like appeared on the domain within the timeout."""


class UnsupportedVehicleError(VehicleLinkError):
    """The vehicle speaks a message set this program refuses (PX4 v1.14)."""


class MessageSetMismatchError(VehicleLinkError):
    """The vehicle speaks another message set than the one configured, or none known."""


@dataclass
class EndpointSnapshot:
    """Remote publications and subscriptions seen so far."""

    publications: dict
    subscriptions: dict


class EndpointWatcher:
    """Collects remote endpoints from the built-in topics of one participant."""

    def __init__(self, participant: DomainParticipant):
        self._own = participant.guid
        self._pubs = BuiltinDataReader(participant, BuiltinTopicDcpsPublication)
        self._subs = BuiltinDataReader(participant, BuiltinTopicDcpsSubscription)
        self.snapshot = EndpointSnapshot({}, {})

    def poll(self) -> EndpointSnapshot:
        """Take newly announced endpoints (endpoints that go away stay listed)."""
        for reader, store in ((self._pubs, self.snapshot.publications),
                              (self._subs, self.snapshot.subscriptions)):
            for sample in reader.take(N=256):
                if sample.participant_key == self._own:
                    continue
                store[sample.key] = Endpoint(sample.topic_name, sample.type_name)
        return self.snapshot

    def detect(self, namespace: str | None) -> Detection:
        snap = self.poll()
        return detect_message_set(snap.publications.values(), snap.subscriptions.values(),
                                  namespace)


def _no_vehicle_message(domain_id, namespace, expected: MessageSet, timeout_s, found) -> str:
    names = set_topic_names(expected, namespace)
    waited = ", ".join(names[k] for k in ("vehicle_status", "vehicle_odometry", "actuator_motors")
                       if k in names)
    seen = f" (saw only: {', '.join(found)})" if found else ""
    return (f"no PX4 vehicle on DDS domain {domain_id}, namespace {namespace or '(none)'} "
            f"within {timeout_s:g} s: waited for {waited}{seen}. Usual causes: the Micro XRCE-DDS "
            "Agent is not running (or on another domain / UDP port / serial device), or the "
            "uxrce_dds_client is not started on the vehicle (UXRCE_DDS_CFG = 0 / wrong port).")


def wait_for_vehicle(participant: DomainParticipant, expected: MessageSet,
                     namespace: str | None = None, timeout_s: float = 10.0,
                     settle_s: float = 0.3) -> Detection:
    """Wait until the vehicle's endpoints show, then check them against `expected`.

    Returns the Detection when the vehicle speaks `expected`; raises NoVehicleError,
    UnsupportedVehicleError or MessageSetMismatchError with a message a user can act on.
    """
    ns = check_namespace(namespace)
    watcher = EndpointWatcher(participant)
    deadline = time.monotonic() + timeout_s
    detection, last_found, changed_at = watcher.detect(ns), (), time.monotonic()
    while time.monotonic() < deadline:
        detection = watcher.detect(ns)
        if detection.ok and detection.message_set is expected:
            return detection
        if detection.found != last_found:  # endpoints still arriving
            last_found, changed_at = detection.found, time.monotonic()
        elif detection.vehicle_seen and time.monotonic() - changed_at > settle_s:
            break  # the vehicle's endpoints stopped changing: judge what is there
        time.sleep(0.02)
    return _judge(detection, expected, participant.domain_id, ns, timeout_s)


def _judge(detection: Detection, expected: MessageSet, domain_id, namespace, timeout_s):
    if not detection.vehicle_seen:
        raise NoVehicleError(_no_vehicle_message(domain_id, namespace, expected, timeout_s,
                                                 detection.found))
    got = detection.message_set
    if got is not None and not got.supported:
        raise UnsupportedVehicleError(f"the vehicle on namespace {namespace or '(none)'} looks "
                                      f"like PX4 {got.name}: {got.unsupported_reason}")
    if got is expected and detection.ok:
        return detection
    said = f"PX4 message set {got.name}" if got else "no known PX4 message set"
    details = "; ".join(detection.problems) or "topics differ"
    raise MessageSetMismatchError(
        f"configured for PX4 {expected.name} but the vehicle on namespace "
        f"{namespace or '(none)'} speaks {said}: {details}. Set the PX4 version option to the "
        "vehicle's release (1.15, 1.16, 1.17, 1.18).")
