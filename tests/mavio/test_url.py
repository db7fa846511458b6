"""Connection URL parsing: every accepted form (one meaning per scheme on both sides), and clear errors for bad
ones; the plant's old ``tcp:`` server form is refused with a message naming ``tcpin:``."""

import pytest

from mavio import LinkUrlError, parse_url
from mavio.url import refuse_old_tcp_server


@pytest.mark.parametrize("text, kind, host, port", [
    ("udp://:14540", "udpin", "127.0.0.1", 14540),          # loopback by default, not all interfaces
    ("udp://0.0.0.0:14540", "udpin", "0.0.0.0", 14540),
    ("udp://192.168.1.5:14550", "udpin", "192.168.1.5", 14550),
    ("udpin:127.0.0.1:14540", "udpin", "127.0.0.1", 14540),
    ("udpin://:14540", "udpin", "127.0.0.1", 14540),
    ("udpin::14540", "udpin", "127.0.0.1", 14540),
    ("udp:localhost:14540", "udpin", "localhost", 14540),
    ("udpout:10.0.0.2:14580", "udpout", "10.0.0.2", 14580),
    ("udpout://127.0.0.1:14580", "udpout", "127.0.0.1", 14580),
    ("tcp:127.0.0.1:5760", "tcpout", "127.0.0.1", 5760),     # a client, as in pymavlink and MAVSDK
    ("tcp://localhost:5760", "tcpout", "localhost", 5760),
    ("tcp::5760", "tcpout", "127.0.0.1", 5760),
    ("tcpout:127.0.0.1:5760", "tcpout", "127.0.0.1", 5760),
    ("tcpout://127.0.0.1:5760", "tcpout", "127.0.0.1", 5760),
    ("tcpin:0.0.0.0:4560", "tcpin", "0.0.0.0", 4560),       # a server
    ("tcpin://:4560", "tcpin", "127.0.0.1", 4560),
    ("tcpin::0", "tcpin", "127.0.0.1", 0),
    ("udp://[::1]:14540", "udpin", "::1", 14540),
    ("UDP://:14540", "udpin", "127.0.0.1", 14540),
    ("udp://:0", "udpin", "127.0.0.1", 0),                  # ephemeral port when listening
])
def test_network_forms(text, kind, host, port):
    url = parse_url(text)
    assert (url.kind, url.host, url.port) == (kind, host, port)
    assert url.text == text


@pytest.mark.parametrize("text, device, baud", [
    ("serial:/dev/ttyACM0:921600", "/dev/ttyACM0", 921600),
    ("serial:///dev/ttyUSB1:57600", "/dev/ttyUSB1", 57600),
    ("serial:/dev/ttyACM0", "/dev/ttyACM0", 921600),
    ("/dev/ttyACM0:921600", "/dev/ttyACM0", 921600),
    ("/dev/ttyAMA0:115200", "/dev/ttyAMA0", 115200),
    ("/dev/ttyACM0", "/dev/ttyACM0", 921600),
    ("/dev/serial/by-path/pci-0000:00:14.0-usb-0:2:1.0", "/dev/serial/by-path/pci-0000:00:14.0-usb-0:2:1.0", 921600),
    ("/dev/serial/by-path/pci-0000:00:14.0-usb-0:2:1.0:57600",
     "/dev/serial/by-path/pci-0000:00:14.0-usb-0:2:1.0", 57600),
])
def test_serial_forms(text, device, baud):
    url = parse_url(text)
    assert (url.kind, url.device, url.baud) == ("serial", device, baud)


def test_tlog_forms():
    assert parse_url("tlog:/tmp/a.tlog").kind == "tlog"
    assert parse_url("replay:/tmp/a.tlog").device == "/tmp/a.tlog"
    assert parse_url("flight.tlog").device == "flight.tlog"


def test_canonical_string():
    assert str(parse_url("udp://:14540")) == "udpin://127.0.0.1:14540"
    assert str(parse_url("/dev/ttyACM0:57600")) == "serial:/dev/ttyACM0:57600"
    assert str(parse_url("udp://[::1]:5")) == "udpin://[::1]:5"
    assert str(parse_url("tcp::5760")) == "tcpout://127.0.0.1:5760"
    assert str(parse_url("tcpin:localhost:4560")) == "tcpin://localhost:4560"


@pytest.mark.parametrize("text, why", [
    ("", "empty"),
    ("udp://14540", "missing ':PORT'"),
    ("udp://:port", "not a number"),
    ("udp://:70000", "out of range"),
    ("udpout:127.0.0.1:0", "port 0 is only allowed when listening"),
    ("tcp:host", "missing ':PORT'"),
    ("tcp:127.0.0.1:0", "port 0 is only allowed when listening"),
    ("http://example.com:80", "unknown scheme 'http'"),
    ("serial:/dev/ttyACM0:fast", "not a positive integer"),
    ("serial:/dev/ttyACM0:12345", "not a standard serial rate"),
    ("serial:", "missing serial device"),
    ("udp://a b:1", "not a host"),
    ("udp://1:2:3", "too many ':'"),
    ("tlog:", "missing log file"),
])
def test_bad_urls_raise_clear_errors(text, why):
    with pytest.raises(LinkUrlError) as err:
        parse_url(text)
    assert why in str(err.value)
    assert repr(text) in str(err.value)  # the message quotes what the user wrote


def test_non_string_is_refused():
    with pytest.raises(LinkUrlError, match="must be a string"):
        parse_url(14540)


def test_the_plants_old_tcp_server_form_is_refused_naming_tcpin():
    for text in ("tcp:127.0.0.1:4560", "tcp://127.0.0.1:4560", "TCP:127.0.0.1:4560"):
        with pytest.raises(LinkUrlError) as err:
            refuse_old_tcp_server("--hil", text)
        assert "tcpin:127.0.0.1:4560" in str(err.value) and "--hil" in str(err.value)
    for text in ("tcpin:127.0.0.1:4560", "tcpout:127.0.0.1:4560", "udpin::14540", "serial:/dev/ttyACM0", "none"):
        refuse_old_tcp_server("--hil", text)  # passes
