"""dds:// URLs: the forms, and a clear error for each bad part (domain, namespace, version, options)."""

import pytest

from unicontrol_offboard.link.dds.url import is_dds_url, parse_dds_url
from unicontrol_offboard.link.errors import LinkUrlError
from unicontrol_offboard.link.factory import max_outputs


def test_forms():
    u = parse_dds_url("dds://0")
    assert (u.domain_id, u.namespace, u.message_set.name, u.network.interface) == (0, None, "1.16", None)
    u = parse_dds_url("dds://0/uav_1?px4=1.15")
    assert (u.domain_id, u.namespace, u.message_set.name) == (0, "uav_1", "1.15")
    assert parse_dds_url("dds://7/uav_2/?px4=v1.17.0").message_set.name == "1.16"
    assert parse_dds_url("dds://1?px4=main").message_set.name == "1.18"
    u = parse_dds_url("dds://3?iface=127.0.0.1&peer=127.0.0.2&peer=127.0.0.3")
    assert u.network.interface == "127.0.0.1" and u.network.peers == ("127.0.0.2", "127.0.0.3")
    assert parse_dds_url("dds://3?iface=lo").network.peers == ("127.0.0.1",)  # the named interface's address
    assert parse_dds_url("dds://0?px4=1.14").message_set.supported is False  # parsed, refused by the link
    assert is_dds_url(" DDS://0") and not is_dds_url("udp://:14540") and max_outputs("udp://:14540") == 8
    assert max_outputs("dds://0") is None


@pytest.mark.parametrize("text,says", [
    ("dds://", "missing the domain"), ("dds://x1", "not a number"), ("dds://233", "0 … 232"),
    ("dds://0/9lives", "namespace"), ("dds://0/uav-1", "namespace"), ("dds://0?px4=1.13", "MAVLink"),
    ("dds://0?px4=2.0", "use 1.15"), ("dds://0?color=red", "unknown option 'color'"),
    ("dds://0?px4=1.15&px4=1.16", "twice"), ("dds://0?px4=", "no value"),
    ("dds://0?peer=10.0.0.2", "needs iface"), ("dds://0?iface=nonexistent9", "no IPv4 address"),
])
def test_errors_say_what_is_wrong(text, says):
    with pytest.raises(LinkUrlError) as exc:
        parse_dds_url(text)
    assert says in str(exc.value) and repr(text) in str(exc.value)
