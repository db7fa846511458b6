"""Cyclone DDS configuration that keeps discovery and traffic on this machine.

With no configuration Cyclone picks the first multicast-capable NIC and multicasts SPDP there;
PX4-DDS-NOTES.md names that pitfall. Here the default is loopback only: the participant binds to
127.0.0.1, multicast is off (Linux ``lo`` has no MULTICAST flag) and discovery is unicast to
127.0.0.1 on the well-known participant-index ports, with a short SPDP interval so a late joiner
is found in well under a second instead of Cyclone's default 30 s. Naming an interface (address
or name) moves the traffic there, with unicast peers given explicitly.

Parallel flights are isolated by DDS domain id: domains use disjoint port ranges
(7400 + 250 * domain), so two flights on different domains never see each other.
``pick_free_domain`` finds a domain whose discovery ports are free on 127.0.0.1.
"""
from __future__ import annotations

import socket
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

LOOPBACK = "127.0.0.1"
MAX_DOMAIN_ID = 232  # highest id the RTPS port mapping fits into 16 bits (7400 + 250 * 232)
PORT_BASE, DOMAIN_GAIN, PARTICIPANT_GAIN, UNICAST_DISCOVERY_OFFSET = 7400, 250, 2, 10


class ConfigError(ValueError):
    """A DDS network setting that cannot be used (names the setting)."""


@dataclass(frozen=True)
class DdsNetwork:
    """Where DDS traffic goes.

    interface: None = loopback only (the default); else an IPv4 address or interface name.
    peers: unicast discovery addresses (default: the interface's own host, 127.0.0.1).
    spdp_interval_s: how often participants re-announce themselves.
    max_participants: participant indices probed per peer (each process on a domain takes one).
    """

    interface: str | None = None
    peers: tuple[str, ...] = field(default=(LOOPBACK,))
    spdp_interval_s: float = 0.5
    max_participants: int = 16

    def __post_init__(self) -> None:
        if not 0.05 <= self.spdp_interval_s <= 30.0:
            raise ConfigError(f"DdsNetwork.spdp_interval_s={self.spdp_interval_s}: need 0.05 … 30 s")
        if not 1 <= self.max_participants <= 120:
            raise ConfigError(f"DdsNetwork.max_participants={self.max_participants}: need 1 … 120")
        if not self.peers:
            raise ConfigError("DdsNetwork.peers is empty: discovery needs at least one peer address")


def check_domain_id(domain_id: int) -> int:
    """Return domain_id if the RTPS port mapping can use it, else raise ConfigError."""
    if isinstance(domain_id, bool) or not isinstance(domain_id, int) or not 0 <= domain_id <= MAX_DOMAIN_ID:
        raise ConfigError(f"DDS domain id {domain_id!r}: need an integer 0 … {MAX_DOMAIN_ID}")
    return domain_id


def _interface_xml(net: DdsNetwork) -> str:
    if net.interface is None:
        return f'<NetworkInterface address="{LOOPBACK}" multicast="false"/>'
    value = escape(net.interface, {'"': "&quot;"})
    attr = "address" if net.interface.replace(".", "").isdigit() else "name"
    return f'<NetworkInterface {attr}="{value}" multicast="false"/>'


def cyclone_xml(domain_id: int, net: DdsNetwork | None = None) -> str:
    """Cyclone DDS XML for one domain (usable as CYCLONEDDS_URI contents or Domain(config=...))."""
    net = net or DdsNetwork()
    check_domain_id(domain_id)
    peers = "".join(f'<Peer address="{escape(p, {chr(34): "&quot;"})}"/>' for p in net.peers)
    return (
        '<CycloneDDS xmlns="https://cdds.io/config">'
        f'<Domain id="{domain_id}">'
        "<General>"
        f"<Interfaces>{_interface_xml(net)}</Interfaces>"
        "<AllowMulticast>false</AllowMulticast>"
        "</General>"
        "<Discovery>"
        "<ParticipantIndex>auto</ParticipantIndex>"
        f"<MaxAutoParticipantIndex>{net.max_participants - 1}</MaxAutoParticipantIndex>"
        f"<Peers>{peers}</Peers>"
        f"<SPDPInterval>{net.spdp_interval_s:g}s</SPDPInterval>"
        "</Discovery>"
        "</Domain>"
        "</CycloneDDS>"
    )


def discovery_port(domain_id: int, participant_index: int = 0) -> int:
    """The unicast SPDP port of one participant index (RTPS default port mapping)."""
    check_domain_id(domain_id)
    return (PORT_BASE + DOMAIN_GAIN * domain_id + UNICAST_DISCOVERY_OFFSET
            + PARTICIPANT_GAIN * participant_index)


def _port_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        try:
            sock.bind((LOOPBACK, port))
        except OSError:
            return False
    return True


def pick_free_domain(start: int = 1, exclude: frozenset[int] = frozenset()) -> int:
    """First domain id >= start whose participant-0 discovery port is free on 127.0.0.1.

    A free port means no participant of that domain runs here now; the caller should create its
    participant promptly (another process could take the domain in between).
    """
    for domain_id in range(check_domain_id(start), MAX_DOMAIN_ID + 1):
        if domain_id not in exclude and _port_free(discovery_port(domain_id)):
            return domain_id
    raise ConfigError(f"no free DDS domain id in {start} … {MAX_DOMAIN_ID} on {LOOPBACK}")


_DOMAINS: dict[int, tuple[object, str]] = {}


def open_participant(domain_id: int, net: DdsNetwork | None = None):
    """A DomainParticipant on `domain_id` configured by cyclone_xml(domain_id, net).

    Cyclone allows one configured Domain per id and process; it is created on first use and kept
    for the life of the process. Asking for the same id with another network raises ConfigError.
    """
    from cyclonedds.domain import Domain, DomainParticipant  # heavy import, only when used

    xml = cyclone_xml(domain_id, net)
    if domain_id in _DOMAINS:
        if _DOMAINS[domain_id][1] != xml:
            raise ConfigError(f"DDS domain {domain_id} is already open in this process with "
                              "another network configuration")
    else:
        _DOMAINS[domain_id] = (Domain(domain_id, xml), xml)
    return DomainParticipant(domain_id)


def loopback_uri() -> str:
    """A CYCLONEDDS_URI value for 'any' domain that keeps Cyclone on 127.0.0.1 (safety net for
    participants created without open_participant)."""
    return cyclone_xml(0).replace('<Domain id="0">', '<Domain id="any">')
