"""(c) Topic names per message set and namespace, as PX4's generate_topic_name builds them."""
import pytest

from px4dds.topics import (TopicNameError, check_namespace, namespace_for_index, parse_topic_name,
                           set_topic_names, topic_name)
from px4dds.types.sets import MESSAGE_SETS


def test_v1_15_names_have_no_version_suffix():
    names = set_topic_names(MESSAGE_SETS["1.15"])
    assert names["vehicle_status"] == "rt/fmu/out/vehicle_status"
    assert names["actuator_motors"] == "rt/fmu/in/actuator_motors"
    assert names["actuator_servos"] == "rt/fmu/in/actuator_servos"
    assert all("_v" not in n.rsplit("/", 1)[1] for n in names.values())


def test_v1_16_versions_vehicle_status_only():
    names = set_topic_names(MESSAGE_SETS["1.16"])
    assert names["vehicle_status"] == "rt/fmu/out/vehicle_status_v1"
    assert names["vehicle_command_ack"] == "rt/fmu/out/vehicle_command_ack"
    assert names["actuator_servos"] == "rt/fmu/in/actuator_servos"
    assert names["vehicle_odometry"] == "rt/fmu/out/vehicle_odometry"


def test_v1_18_names():
    names = set_topic_names(MESSAGE_SETS["1.18"], "uav_3")
    assert names == {
        "offboard_control_mode": "rt/uav_3/fmu/in/offboard_control_mode",
        "vehicle_command": "rt/uav_3/fmu/in/vehicle_command",
        "vehicle_thrust_setpoint": "rt/uav_3/fmu/in/vehicle_thrust_setpoint",
        "vehicle_torque_setpoint": "rt/uav_3/fmu/in/vehicle_torque_setpoint",
        "actuator_motors": "rt/uav_3/fmu/in/actuator_motors",
        "actuator_servos": "rt/uav_3/fmu/in/actuator_servos_v1",
        "vehicle_odometry": "rt/uav_3/fmu/out/vehicle_odometry",
        "vehicle_control_mode": "rt/uav_3/fmu/out/vehicle_control_mode",
        "vehicle_land_detected": "rt/uav_3/fmu/out/vehicle_land_detected",
        "vehicle_status": "rt/uav_3/fmu/out/vehicle_status_v4",
        "vehicle_command_ack": "rt/uav_3/fmu/out/vehicle_command_ack_v1",
    }


def test_v1_14_marker_has_no_actuator_topics():
    topics = MESSAGE_SETS["1.14"].topics
    assert not MESSAGE_SETS["1.14"].direct_actuators
    assert not {"actuator_motors", "actuator_servos", "vehicle_thrust_setpoint",
                "vehicle_torque_setpoint"} & set(topics)
    assert not MESSAGE_SETS["1.14"].supported


@pytest.mark.parametrize("index,expected", [(-1, None), (0, "uav_0"), (9999, "uav_9999")])
def test_namespace_index(index, expected):
    assert namespace_for_index(index) == expected


@pytest.mark.parametrize("bad", [-2, 10000, True, 1.0])
def test_namespace_index_out_of_range(bad):
    with pytest.raises(TopicNameError, match="UXRCE_DDS_NS_IDX"):
        namespace_for_index(bad)


def test_namespace_forms():
    assert check_namespace("/uav_1/") == "uav_1"
    assert check_namespace("") is None and check_namespace(None) is None
    assert topic_name("vehicle_odometry", "out", 0, "fleet/uav_2") == \
        "rt/fleet/uav_2/fmu/out/vehicle_odometry"
    for bad in ("1uav", "uav 1", "uav-1", "uav//1"):
        with pytest.raises(TopicNameError, match="namespace"):
            check_namespace(bad)


def test_bad_direction_and_version():
    with pytest.raises(TopicNameError, match="direction"):
        topic_name("vehicle_status", "up")
    with pytest.raises(TopicNameError, match="negative"):
        topic_name("vehicle_status", "out", -1)


@pytest.mark.parametrize("set_name", ["1.14", "1.15", "1.16", "1.18"])
@pytest.mark.parametrize("namespace", [None, "uav_7"])
def test_parse_inverts_build(set_name, namespace):
    message_set = MESSAGE_SETS[set_name]
    for key, name in set_topic_names(message_set, namespace).items():
        parsed = parse_topic_name(name)
        spec = message_set.spec(key)
        assert (parsed.namespace, parsed.direction, parsed.base, parsed.version) == \
            (namespace, spec.direction, key, spec.version)


def test_parse_rejects_other_topics():
    assert parse_topic_name("rt/chatter") is None
    assert parse_topic_name("rt/fmu/sideways/x") is None
    assert parse_topic_name("rq/fmu/in/vehicle_command") is None


def test_unknown_topic_key_is_named():
    with pytest.raises(KeyError, match="1.15 has no topic 'vehicle_status_v1'"):
        MESSAGE_SETS["1.15"].spec("vehicle_status_v1")
