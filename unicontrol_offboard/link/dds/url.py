"""``dds://DOMAIN[/NAMESPACE][?px4=VERSION&iface=INTERFACE]`` — where a PX4 v1.15+ vehicle is on DDS.

==========================================  ===========================================================
``dds://0``                                 DDS domain 0 (PX4's ``UXRCE_DDS_DOM_ID`` default), no namespace
``dds://0/uav_1``                           namespace ``uav_1`` (``UXRCE_DDS_NS_IDX`` = 1, or ``-n uav_1``)
``dds://0/uav_1?px4=1.15``                  the vehicle's PX4 release line (1.15, 1.16, 1.17, 1.18, main);
                                            default the newest stable (px4dds.version.DEFAULT_PX4)
``dds://3?iface=eth0``                      DDS traffic on a named interface (name or IPv4 address);
                                            without ``iface`` everything stays on 127.0.0.1
``dds://0?iface=eth0&peer=192.168.1.5``     unicast discovery peers (repeatable; default: the interface's
                                            own host)
==========================================  ===========================================================

The domain must fit the RTPS port mapping (px4dds.config.MAX_DOMAIN_ID); the namespace follows PX4's
rules (px4dds.topics.check_namespace); the version must name a message set (px4dds.version). PX4
v1.14 parses (so that the link can refuse it with its reason), PX4 <= v1.13 does not (it flies over
MAVLink). Every error is a :class:`~..errors.LinkUrlError` quoting what was written.
"""

from __future__ import annotations

import socket
import struct
from dataclasses import dataclass
from urllib.parse import parse_qsl

from px4dds.config import ConfigError, DdsNetwork, check_domain_id
from px4dds.topics import TopicNameError, check_namespace
from px4dds.types.sets import MessageSet
from px4dds.version import VersionError, parse_px4_version

from ..errors import LinkUrlError

SCHEME = "dds://"
FORMS = "dds://DOMAIN, dds://DOMAIN/NAMESPACE, dds://DOMAIN/NAMESPACE?px4=1.16, dds://DOMAIN?iface=eth0"
_OPTIONS = ("px4", "iface", "peer")


@dataclass(frozen=True)
class DdsUrl:
    """A parsed ``dds://`` URL."""

    text: str
    domain_id: int
    namespace: str | None
    message_set: MessageSet
    network: DdsNetwork

    @property
    def where(self) -> str:
        """'DDS domain 0, namespace uav_1' (for messages)."""
        return f"DDS domain {self.domain_id}, namespace {self.namespace or '(none)'}"


def is_dds_url(text) -> bool:
    return isinstance(text, str) and text.strip().lower().startswith(SCHEME)


def _fail(text: str, why: str) -> LinkUrlError:
    return LinkUrlError(f"bad DDS URL {text!r}: {why} (forms: {FORMS})")


def _options(text: str, query: str) -> dict[str, list[str]]:
    opts: dict[str, list[str]] = {}
    for key, value in parse_qsl(query, keep_blank_values=True, strict_parsing=False):
        if key not in _OPTIONS:
            raise _fail(text, f"unknown option {key!r} (options: {', '.join(_OPTIONS)})")
        if not value:
            raise _fail(text, f"option {key!r} has no value")
        opts.setdefault(key, []).append(value)
    for key in ("px4", "iface"):
        if len(opts.get(key, [])) > 1:
            raise _fail(text, f"option {key!r} given twice")
    if query and not opts:
        raise _fail(text, f"cannot read the options {query!r} (write ?px4=1.16&iface=eth0)")
    return opts


def _domain(text: str, part: str) -> int:
    if not part.isdigit():
        raise _fail(text, f"domain {part!r} is not a number (PX4's UXRCE_DDS_DOM_ID, default 0)")
    try:
        return check_domain_id(int(part))
    except ConfigError as exc:
        raise _fail(text, str(exc)) from None


def _interface_address(text: str, iface: str) -> str:
    """The IPv4 address of an interface given by address or name (Linux SIOCGIFADDR)."""
    if all(p.isdigit() for p in iface.split(".")) and iface.count(".") == 3:
        return iface
    try:
        import fcntl

        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
            packed = fcntl.ioctl(sock.fileno(), 0x8915, struct.pack("256s", iface.encode()[:15]))
        return socket.inet_ntoa(packed[20:24])
    except (OSError, ImportError):
        raise _fail(text, f"interface {iface!r} has no IPv4 address here (name it by address, or "
                          "give peer=ADDRESS of the machine running the Micro XRCE-DDS Agent)") from None


def parse_dds_url(text: str) -> DdsUrl:
    """Parse a ``dds://`` URL (forms in the module docstring). Raises LinkUrlError."""
    if not is_dds_url(text):
        raise LinkUrlError(f"not a DDS URL: {text!r} (forms: {FORMS})")
    rest = text.strip()[len(SCHEME):]
    rest, _, query = rest.partition("?")
    domain_s, _, ns_s = rest.partition("/")
    if not domain_s:
        raise _fail(text, "missing the domain id (dds://0 for PX4's default)")
    domain = _domain(text, domain_s)
    try:
        namespace = check_namespace(ns_s) if ns_s.strip("/") else None
    except TopicNameError as exc:
        raise _fail(text, str(exc)) from None
    opts = _options(text, query)
    try:
        message_set = parse_px4_version(opts.get("px4", [None])[0])
    except VersionError as exc:
        raise _fail(text, str(exc)) from None
    iface = opts.get("iface", [None])[0]
    peers = tuple(opts.get("peer", ()))
    if peers and iface is None:
        raise _fail(text, "peer= needs iface= (on loopback the peer is this machine)")
    if iface is not None and not peers:
        peers = (_interface_address(text, iface),)  # the agent on this host, reached over that interface
    try:
        network = DdsNetwork(iface, peers) if iface is not None else DdsNetwork()
    except ConfigError as exc:
        raise _fail(text, str(exc)) from None
    return DdsUrl(text.strip(), domain, namespace, message_set, network)
