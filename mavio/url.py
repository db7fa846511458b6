"""Connection URLs as users write them for pymavlink and MAVSDK, parsed into a typed :class:`LinkUrl`.

One meaning per scheme, on both sides (the offboard link and the plant); ``HOST`` may be a name, an IPv4
address or ``[IPv6]``:

==============================================  ==============  ==============================================
You write                                       ``kind``        Means
==============================================  ==============  ==============================================
``udpin:HOST:PORT``, ``udpin://HOST:PORT``,     ``udpin``       bind HOST:PORT and listen; the first sender of
``udp://HOST:PORT``, ``udp:HOST:PORT``                          a valid frame is the partner (:mod:`.udp`)
``udpout:HOST:PORT``, ``udpout://HOST:PORT``    ``udpout``      send to HOST:PORT (pinned) from a free port
``tcpin:HOST:PORT``, ``tcpin://HOST:PORT``      ``tcpin``       TCP server, one client at a time (:mod:`.tcp`)
``tcp:HOST:PORT``, ``tcp://``, ``tcpout:``,     ``tcpout``      TCP client
``tcpout://``
``serial:/dev/ttyACM0:921600``,                 ``serial``      serial device and baud (baud defaults to
``serial:///dev/…``, ``/dev/ttyACM0[:BAUD]``                    921600)
``tlog:PATH``, ``replay:PATH``, ``PATH.tlog``   ``tlog``        replay a recorded telemetry log
==============================================  ==============  ==============================================

This is pymavlink's grammar (``udpin``/``udpout``/``udp`` = listen, ``tcp`` = client, ``tcpin`` = server)
and MAVSDK's (``udp://`` listens, ``tcpin://``/``tcpout://``).

**Loopback by default.** Where the host is left out (``udp://:14540``, ``udpin::14540``, ``tcpin::4560``)
the link uses ``127.0.0.1`` — not all interfaces as MAVSDK and pymavlink do — so that nothing is exposed to
the network unless asked for. Write ``udp://0.0.0.0:14540`` to listen on every interface.

Port 0 is allowed for the listening forms only (``udpin``, ``tcpin``: the OS picks a free port).

**The plant's old ``tcp:HOST:PORT``** meant a TCP *server* (PX4's ``simulator_mavlink`` connects to it).
Here ``tcp:`` is a client on both sides; ``unicontrol-plant`` refuses ``tcp:`` with a message naming
``tcpin:`` (:func:`refuse_old_tcp_server`) rather than silently connecting out — one meaning per scheme.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import LinkUrlError

DEFAULT_HOST = "127.0.0.1"
DEFAULT_BAUD = 921600

_FORMS = (
    "udp://:14540, udpin:HOST:PORT, udpout:HOST:PORT, tcpin:HOST:PORT, tcp:HOST:PORT, "
    "serial:/dev/ttyACM0:921600, /dev/ttyACM0:921600, tlog:FILE.tlog"
)
_NETWORK = (  # (kind, prefixes, listening)
    ("udpout", ("udpout://", "udpout:"), False),
    ("udpin", ("udp://", "udpin://", "udpin:", "udp:"), True),
    ("tcpin", ("tcpin://", "tcpin:"), True),
    ("tcpout", ("tcp://", "tcpout://", "tcp:", "tcpout:"), False),
)


@dataclass(frozen=True, slots=True)
class LinkUrl:
    """A parsed connection URL. ``kind``: ``udpin``, ``udpout``, ``tcpin``, ``tcpout``, ``serial``, ``tlog``."""

    kind: str
    text: str
    host: str | None = None
    port: int | None = None
    device: str | None = None
    baud: int | None = None

    @property
    def listening(self) -> bool:
        return self.kind in ("udpin", "tcpin")

    def __str__(self) -> str:
        if self.port is not None:
            host = f"[{self.host}]" if self.host and ":" in self.host else self.host
            return f"{self.kind}://{host}:{self.port}"
        if self.kind == "serial":
            return f"serial:{self.device}:{self.baud}"
        return f"tlog:{self.device}"


def _fail(text: str, why: str) -> LinkUrlError:
    return LinkUrlError(f"bad connection URL {text!r}: {why} (forms: {_FORMS})")


def _host_port(text: str, rest: str, *, listen: bool) -> tuple[str, int]:
    if rest.startswith("["):  # [IPv6]:PORT
        close = rest.find("]")
        if close < 0 or rest[close + 1 : close + 2] != ":":
            raise _fail(text, "an IPv6 host is written [ADDR]:PORT")
        host, port_s = rest[1:close], rest[close + 2 :]
    else:
        if ":" not in rest:
            raise _fail(text, "missing ':PORT'")
        host, port_s = rest.rsplit(":", 1)
        if ":" in host:
            raise _fail(text, "too many ':' (write an IPv6 host as [ADDR]:PORT)")
    host = host.strip() or DEFAULT_HOST
    if any(c.isspace() for c in host) or "/" in host:
        raise _fail(text, f"host {host!r} is not a host name or address")
    if not port_s.isdigit():
        raise _fail(text, f"port {port_s!r} is not a number")
    port = int(port_s)
    if port > 65535:
        raise _fail(text, f"port {port} is out of range 0..65535")
    if port == 0 and not listen:
        raise _fail(text, "port 0 is only allowed when listening")
    return host, port


def _check_baud(text: str, baud_s: str) -> int:
    if not baud_s.isdigit() or int(baud_s) <= 0:
        raise _fail(text, f"baud {baud_s!r} is not a positive integer")
    baud = int(baud_s)
    try:
        import termios
    except ImportError:  # not POSIX: let the transport decide
        return baud
    if not hasattr(termios, f"B{baud}"):
        raise _fail(text, f"baud {baud} is not a standard serial rate on this system")
    return baud


def _serial(text: str, rest: str) -> LinkUrl:
    while rest.startswith("//"):  # serial:///dev/ttyACM0 -> /dev/ttyACM0
        rest = rest[2:] if rest.startswith("///") else rest[1:]
    device, baud = rest, DEFAULT_BAUD
    if ":" in rest:
        head, tail = rest.rsplit(":", 1)
        if tail.isdigit() or (tail and not any(c in tail for c in "/.-")):
            device, baud = head, _check_baud(text, tail)
    if not device:
        raise _fail(text, "missing serial device")
    return LinkUrl("serial", text, device=device, baud=baud)


def parse_url(text: str) -> LinkUrl:
    """Parse a connection URL (forms in the module docstring). Raises :class:`LinkUrlError`."""
    if not isinstance(text, str):
        raise LinkUrlError(f"connection URL must be a string, not {type(text).__name__}")
    s = text.strip()
    if not s:
        raise _fail(text, "empty")
    low = s.lower()
    for kind, prefixes, listen in _NETWORK:
        for prefix in prefixes:
            if low.startswith(prefix):
                host, port = _host_port(text, s[len(prefix) :], listen=listen)
                return LinkUrl(kind, text, host=host, port=port)
    if low.startswith("serial:"):
        return _serial(text, s[len("serial:") :])
    if low.startswith(("tlog:", "replay:")):
        path = s.split(":", 1)[1]
        if not path:
            raise _fail(text, "missing log file")
        return LinkUrl("tlog", text, device=path)
    if low.endswith(".tlog"):
        return LinkUrl("tlog", text, device=s)
    if s.startswith("/"):
        return _serial(text, s)
    scheme = s.split(":", 1)[0] if ":" in s else s
    raise _fail(text, f"unknown scheme {scheme!r}")


def refuse_old_tcp_server(option: str, text: str) -> None:
    """The plant's command line: ``tcp:HOST:PORT`` used to mean a server there. Raise :class:`LinkUrlError`
    naming ``tcpin:`` for it (``tcpout:`` — an explicit client — and every other form pass)."""
    low = text.strip().lower()
    if low.startswith(("tcp:", "tcp://")):
        rest = text.strip()[len("tcp://") if low.startswith("tcp://") else len("tcp:"):]
        raise LinkUrlError(
            f"{option} {text!r}: tcp: is now a TCP client on both sides; for the plant's TCP server (PX4's "
            f"simulator_mavlink connects to it) write tcpin:{rest} (or tcpout:{rest} to connect out)")
