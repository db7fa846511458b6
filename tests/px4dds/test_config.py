"""Cyclone configuration: loopback by default, named interface on request, bad values refused
with the setting named, free-domain picking, and domain isolation between real participants."""
import time
import xml.etree.ElementTree as ET

import pytest
from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsParticipant

from px4dds.config import (ConfigError, DdsNetwork, cyclone_xml, discovery_port, loopback_uri,
                           open_participant, pick_free_domain)

NS = {"c": "https://cdds.io/config"}


def _parse(xml: str):
    return ET.fromstring(xml)


def test_default_is_loopback_unicast_discovery():
    root = _parse(cyclone_xml(5))
    assert root.find("c:Domain", NS).get("id") == "5"
    iface = root.find(".//c:Interfaces/c:NetworkInterface", NS)
    assert iface.get("address") == "127.0.0.1" and iface.get("multicast") == "false"
    assert root.find(".//c:AllowMulticast", NS).text == "false"
    assert [p.get("address") for p in root.findall(".//c:Peers/c:Peer", NS)] == ["127.0.0.1"]
    assert root.find(".//c:SPDPInterval", NS).text == "0.5s"
    assert root.find(".//c:ParticipantIndex", NS).text == "auto"


def test_named_interface_and_peers():
    root = _parse(cyclone_xml(0, DdsNetwork(interface="eth1", peers=("10.0.0.2",),
                                            spdp_interval_s=1.0)))
    assert root.find(".//c:NetworkInterface", NS).get("name") == "eth1"
    assert root.find(".//c:Peer", NS).get("address") == "10.0.0.2"
    assert _parse(cyclone_xml(0, DdsNetwork(interface="192.168.1.5"))).find(
        ".//c:NetworkInterface", NS).get("address") == "192.168.1.5"


def test_loopback_uri_covers_any_domain():
    assert '<Domain id="any">' in loopback_uri() and "127.0.0.1" in loopback_uri()


@pytest.mark.parametrize("kwargs,key", [({"spdp_interval_s": 0.0}, "spdp_interval_s"),
                                        ({"max_participants": 0}, "max_participants"),
                                        ({"peers": ()}, "peers")])
def test_bad_network_settings_are_named(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        DdsNetwork(**kwargs)


@pytest.mark.parametrize("bad", [-1, 233, "0", True])
def test_bad_domain_ids(bad):
    with pytest.raises(ConfigError, match="domain id"):
        cyclone_xml(bad)


def test_discovery_port_follows_rtps_mapping():
    assert discovery_port(0) == 7410 and discovery_port(1, 2) == 7664


def test_pick_free_domain_skips_a_domain_in_use():
    domain_id = pick_free_domain(start=100)
    participant = open_participant(domain_id)
    assert pick_free_domain(start=domain_id) > domain_id
    assert participant.guid


def _sees_other(participant, timeout_s: float) -> bool:
    reader = BuiltinDataReader(participant, BuiltinTopicDcpsParticipant)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if any(s.key != participant.guid for s in reader.read(N=16)):
            return True
        time.sleep(0.02)
    return False


def test_domains_are_isolated():
    first = pick_free_domain(start=110)
    second = pick_free_domain(start=first + 1)
    a, b = open_participant(first), open_participant(second)
    assert not _sees_other(a, 0.8) and not _sees_other(b, 0.1)
    c = open_participant(first)
    assert _sees_other(a, 3.0) and c.guid


def test_same_domain_other_network_refused():
    domain_id = pick_free_domain(start=120)
    open_participant(domain_id)
    with pytest.raises(ConfigError, match=f"domain {domain_id} is already open"):
        open_participant(domain_id, DdsNetwork(spdp_interval_s=2.0))
