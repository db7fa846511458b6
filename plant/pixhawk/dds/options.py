"""``unicontrol-plant``'s DDS options (``--dds`` and its companions) and the :class:`~.face.DdsConfig` they make;
bad values are ValueErrors naming the option (the command line exits 2). cyclonedds is imported only with
``--dds``."""

from __future__ import annotations

NAMES = ("dds_domain", "dds_namespace", "px4", "dds_iface")


def add_arguments(parser) -> None:
    d = parser.add_argument_group("uXRCE-DDS (pixhawk mode)")
    d.add_argument("--dds", action="store_true", help="speak PX4 v1.15+'s uXRCE-DDS to the offboard process")
    d.add_argument("--dds-domain", default=None, metavar="N", help="DDS domain id 0..232 (default 0)")
    d.add_argument("--dds-namespace", default=None, metavar="NS", help="topic namespace, e.g. uav_1")
    d.add_argument("--px4", default=None, metavar="VERSION",
                   help="PX4 message set: 1.15, 1.16 (default), 1.17, 1.18/main, or 1.14 (no actuator topics)")
    d.add_argument("--dds-iface", default=None, metavar="IFACE", help="network interface (default loopback)")
    d.add_argument("--dds-peer", action="append", default=[], metavar="ADDR", help="unicast discovery peer")


def config(args):
    """The DdsConfig of ``--dds ...``, None without ``--dds``."""
    given = [f"--{n.replace('_', '-')}" for n in NAMES if getattr(args, n) is not None]
    given += ["--dds-peer"] if args.dds_peer else []
    if not args.dds:
        if given:
            raise ValueError(f"{given[0]} needs --dds")
        return None
    if args.mode != "pixhawk":
        raise ValueError("--dds: only in --mode pixhawk (in hil mode PX4 itself speaks to the offboard process)")
    from px4dds.config import ConfigError, check_domain_id
    from px4dds.topics import TopicNameError, check_namespace
    from px4dds.version import VersionError, parse_px4_version

    from plant.pixhawk.dds.face import DdsConfig
    try:
        domain = check_domain_id(int(args.dds_domain)) if args.dds_domain is not None else 0
    except (ValueError, ConfigError) as e:
        raise ValueError(f"--dds-domain {args.dds_domain!r}: {e}") from None
    try:
        namespace = check_namespace(args.dds_namespace)
    except TopicNameError as e:
        raise ValueError(f"--dds-namespace: {e}") from None
    try:
        message_set = parse_px4_version(args.px4)
    except VersionError as e:
        raise ValueError(f"--px4: {e}") from None
    return DdsConfig(message_set, domain, namespace, args.dds_iface, tuple(args.dds_peer) or ("127.0.0.1",))
