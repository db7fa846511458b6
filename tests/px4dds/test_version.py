"""(d) Version strings -> message sets; detection of a vehicle's message set from its topic and
type names (pure), and against real Cyclone participants: a matching vehicle, a v1.14 vehicle
(refused), a wrong message set, and no vehicle at all."""
import pytest

from px4dds.config import open_participant, pick_free_domain
from px4dds.discovery import (MessageSetMismatchError, NoVehicleError, UnsupportedVehicleError,
                              wait_for_vehicle)
from px4dds.endpoints import px4_side
from px4dds.topics import set_topic_names, topic_name
from px4dds.types.messages import dds_type_name
from px4dds.types.sets import MESSAGE_SETS
from px4dds.version import (DEFAULT_PX4, Endpoint, VersionError, detect_message_set,
                            parse_px4_version)


@pytest.mark.parametrize("text,expected", [
    ("1.15", "1.15"), ("v1.15.4", "1.15"), ("1.16", "1.16"), ("1.17", "1.16"),
    ("v1.17.0", "1.16"), ("1.18", "1.18"), ("main", "1.18"), ("1.14", "1.14"), (None, "1.16")])
def test_parse(text, expected):
    assert parse_px4_version(text).name == expected


def test_default_is_newest_stable():
    assert DEFAULT_PX4 == "1.16" and parse_px4_version("").name == "1.16"


@pytest.mark.parametrize("bad", ["1.13", "2.0", "latest", "1.19"])
def test_parse_rejects(bad):
    with pytest.raises(VersionError, match=repr(bad)):
        parse_px4_version(bad)


def _endpoints(message_set, namespace=None, status_version=None):
    """Publications (fmu/out) and subscriptions (fmu/in) a vehicle of `message_set` announces."""
    pubs, subs = [], []
    for key, spec in message_set.topics.items():
        version = status_version if key == "vehicle_status" and status_version else spec.version
        ep = Endpoint(topic_name(key, spec.direction, version, namespace),
                      dds_type_name(spec.message))
        (pubs if spec.direction == "out" else subs).append(ep)
    return pubs, subs


@pytest.mark.parametrize("name", ["1.15", "1.16", "1.18"])
@pytest.mark.parametrize("namespace", [None, "uav_2"])
def test_detect_each_set(name, namespace):
    detection = detect_message_set(*_endpoints(MESSAGE_SETS[name], namespace), namespace)
    assert detection.ok and detection.message_set.name == name


def test_detect_v1_14_is_refused():
    detection = detect_message_set(*_endpoints(MESSAGE_SETS["1.14"]))
    assert detection.message_set.name == "1.14" and not detection.ok
    assert "actuator_motors" in detection.problems[0]


def test_detect_other_namespace_sees_nothing():
    detection = detect_message_set(*_endpoints(MESSAGE_SETS["1.18"], "uav_1"), "uav_2")
    assert not detection.vehicle_seen and detection.message_set is None


@pytest.mark.parametrize("version,words", [(3, "between v1.16 and release/1.18"),
                                           (5, "newer than release/1.18")])
def test_detect_unknown_status_version(version, words):
    detection = detect_message_set(*_endpoints(MESSAGE_SETS["1.18"], status_version=version))
    assert detection.message_set is None and words in detection.problems[0]


def test_detect_wrong_type_name():
    pubs, subs = _endpoints(MESSAGE_SETS["1.16"])
    pubs = [Endpoint(p.topic, "px4_msgs::msg::VehicleOdometry") if "odometry" in p.topic else p
            for p in pubs]
    detection = detect_message_set(pubs, subs)
    assert not detection.ok
    assert any("type px4_msgs::msg::VehicleOdometry" in p for p in detection.problems)


def test_detect_mixed_versions_names_the_topic():
    pubs, subs = _endpoints(MESSAGE_SETS["1.18"])
    subs = [Endpoint("rt/fmu/in/actuator_servos", s.type_name) if "servos" in s.topic else s
            for s in subs]
    detection = detect_message_set(pubs, subs)
    assert any("rt/fmu/in/actuator_servos: version 0" in p for p in detection.problems)


@pytest.fixture
def domain():
    return pick_free_domain(start=80)


def _vehicle(domain_id, set_name, namespace=None):
    return px4_side(open_participant(domain_id), MESSAGE_SETS[set_name], namespace)


def test_real_vehicle_detected(domain):
    vehicle = _vehicle(domain, "1.18", "uav_1")
    detection = wait_for_vehicle(open_participant(domain), MESSAGE_SETS["1.18"], "uav_1", 5.0)
    assert detection.message_set.name == "1.18"
    assert set(set_topic_names(MESSAGE_SETS["1.18"], "uav_1").values()) <= set(detection.found)
    assert vehicle.writers


def test_real_v1_14_vehicle_refused(domain):
    vehicle = _vehicle(domain, "1.14")  # kept alive: its endpoints must exist
    with pytest.raises(UnsupportedVehicleError, match="PX4 1.14.*actuator_motors.*v1.15"):
        wait_for_vehicle(open_participant(domain), MESSAGE_SETS["1.16"], None, 5.0)
    assert vehicle.readers


def test_real_wrong_message_set_said(domain):
    vehicle = _vehicle(domain, "1.18")
    with pytest.raises(MessageSetMismatchError, match="PX4 1.15.*speaks PX4 message set 1.18"):
        wait_for_vehicle(open_participant(domain), MESSAGE_SETS["1.15"], None, 5.0)
    assert vehicle.readers


def test_no_vehicle_names_domain_namespace_topics_causes(domain):
    with pytest.raises(NoVehicleError) as info:
        wait_for_vehicle(open_participant(domain), MESSAGE_SETS["1.16"], "uav_4", 0.5)
    text = str(info.value)
    for words in (f"domain {domain}", "namespace uav_4", "rt/uav_4/fmu/out/vehicle_status_v1",
                  "Agent is not running", "UXRCE_DDS_CFG"):
        assert words in text
