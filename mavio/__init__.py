"""MAVLink I/O for both sides: the offboard link (``unicontrol_offboard.link``) and the plant (``plant``).

It belongs to neither and imports neither (tests/mavio/test_neutral.py); the plant still never imports
``unicontrol_offboard`` (tests/plant/test_no_offboard_import.py). Transports move bytes, the parser turns
them into pymavlink messages, the codec does it fast:

=================  ===========================================================================================
:mod:`.url`        connection URLs, one meaning per scheme on both sides (``udpin``/``udpout``, ``tcpin`` =
                   server, ``tcp``/``tcpout`` = client, ``serial:DEV:BAUD``, ``tlog:PATH``) -> ``LinkUrl``
:mod:`.transport`  the transport interface (``read(timeout_s)``, ``write``, ``fileno``, ``close``,
                   ``describe``, ``stats``) and ``open_transport(url)``
:mod:`.udp`        UDP with one partner: latched from the first valid frame, never stolen (the peer policy)
:mod:`.tcp`        TCP client; TCP server with one client at a time
:mod:`.serial_tty` serial on termios (no pyserial)
:mod:`.tlog`       tlog writer, reader, and a replay transport
:mod:`.framing`    frame parser with its counters (``FrameStats``)
:mod:`.codec`      fast pack/unpack of pymavlink message objects
:mod:`.endpoint`   ``Endpoint``: transport + parser + encoder (the plant's links)
:mod:`.pipe`       ``InProcessLink``: an in-process message pipe (software Pixhawk ⇄ HIL bridge)
:mod:`.fields`     int16/uint16 fields from floats (one rounding)
:mod:`.errors`     ``LinkError`` > ``LinkUrlError``, ``TransportError``
=================  ===========================================================================================
"""

from .endpoint import Endpoint
from .errors import LinkError, LinkUrlError, TransportError
from .framing import FrameParser, FrameStats
from .pipe import InProcessLink
from .tcp import TcpServerTransport, TcpTransport
from .tlog import TlogReplayTransport, TlogWriter, iter_tlog
from .transport import Transport, TransportStats, open_transport
from .udp import UdpTransport
from .url import LinkUrl, parse_url

__all__ = [
    "Endpoint", "LinkError", "LinkUrlError", "TransportError", "FrameParser", "FrameStats", "InProcessLink",
    "TcpServerTransport", "TcpTransport", "TlogReplayTransport", "TlogWriter", "iter_tlog", "Transport",
    "TransportStats", "open_transport", "UdpTransport", "LinkUrl", "parse_url",
]
