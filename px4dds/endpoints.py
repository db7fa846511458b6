"""Open the DDS writers and readers of either side of PX4's bridge, with PX4's QoS.

px4_side: what PX4's uxrce_dds_client (through the agent) creates: a writer per fmu/out topic,
a reader per fmu/in topic. The software Pixhawk uses it; so do test doubles of a vehicle.
offboard_side: the mirror image, for the offboard process.
"""
from dataclasses import dataclass

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from px4dds import qos
from px4dds.topics import spec_topic_name
from px4dds.types.sets import IN, OUT, MessageSet


@dataclass
class BridgeSide:
    """Writers and readers by topic base name (e.g. writers['vehicle_status'])."""

    message_set: MessageSet
    namespace: str | None
    writers: dict
    readers: dict
    topics: dict


def _open(participant, message_set, namespace, write_dir, in_depth, depths=None) -> BridgeSide:
    side = BridgeSide(message_set, namespace, {}, {}, {})
    for key, spec in message_set.topics.items():
        name = spec_topic_name(spec, namespace)
        topic = Topic(participant, name, spec.idl)
        side.topics[key] = topic
        if spec.direction == write_dir:
            wqos = qos.px4_out_writer_qos() if write_dir == OUT else qos.offboard_in_writer_qos()
            side.writers[key] = DataWriter(participant, topic, qos=wqos)
        else:
            depth = (depths or {}).get(key, in_depth)
            rqos = (qos.px4_in_reader_qos(depth) if write_dir == OUT
                    else qos.offboard_out_reader_qos(depth))
            side.readers[key] = DataReader(participant, topic, qos=rqos)
    return side


def px4_side(participant: DomainParticipant, message_set: MessageSet,
             namespace: str | None = None, reader_depth: int = 4) -> BridgeSide:
    """Writers for fmu/out, readers for fmu/in, as PX4 creates them."""
    return _open(participant, message_set, namespace, OUT, reader_depth)


def offboard_side(participant: DomainParticipant, message_set: MessageSet,
                  namespace: str | None = None, reader_depth: int = 1,
                  depths: dict | None = None) -> BridgeSide:
    """Writers for fmu/in, readers for fmu/out, as an offboard computer creates them
    (``depths``: a history depth per topic base name, overriding ``reader_depth``)."""
    return _open(participant, message_set, namespace, IN, reader_depth, depths)
