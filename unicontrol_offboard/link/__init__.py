"""The offboard computer's MAVLink link (pymavlink): URLs, byte transports, tlogs and the session.

Transports move bytes (:mod:`.transport`, :mod:`.serial_tty`, :mod:`.tlog`); one :class:`Session` speaks
the protocol (:mod:`.session`, :mod:`.procedures`); :mod:`.state` turns state messages into the controller's
``State``. See ``README.md`` in this directory.
"""

from .errors import (
    CommandDenied,
    CommandTimeout,
    ConfirmationTimeout,
    LinkError,
    LinkUrlError,
    StreamError,
    TransportError,
    VehicleTimeout,
)
from .framing import LinkStats
from .px4 import VehicleStatus
from .session import DEFAULT_COMPONENT_ID, DEFAULT_SYSTEM_ID, Session, StateEvent
from .state import StateAssembler
from .tlog import TlogReplayTransport, TlogWriter, iter_tlog
from .transport import TcpTransport, Transport, UdpTransport, open_transport
from .url import LinkUrl, parse_url

__all__ = [
    "CommandDenied", "CommandTimeout", "ConfirmationTimeout", "LinkError", "LinkUrlError", "StreamError",
    "TransportError", "VehicleTimeout", "LinkStats", "VehicleStatus", "Session", "StateEvent",
    "DEFAULT_SYSTEM_ID", "DEFAULT_COMPONENT_ID", "StateAssembler", "TlogReplayTransport", "TlogWriter",
    "iter_tlog", "TcpTransport", "Transport", "UdpTransport", "open_transport", "LinkUrl", "parse_url",
]
