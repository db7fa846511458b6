"""The offboard computer's MAVLink link (pymavlink): URLs, byte transports, tlogs and the session.

Transports move bytes (:mod:`.transport`, :mod:`.serial_tty`, :mod:`.tlog`); one :class:`Session` speaks
the protocol, a facade over parts that own their state (:mod:`.session`: :mod:`.core`, :mod:`.commands`,
:mod:`.telemetry`, :mod:`.actuators`, :mod:`.texts`, :mod:`.action`, :mod:`.offboard`); :mod:`.state` turns
state messages into the controller's ``State``. :mod:`.interface` is what a flight needs from any vehicle
link (:class:`VehicleLink`), MAVLink or not. See ``README.md`` in this directory.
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
from .interface import LinkCounters, StateEvent, VehicleLink, VehicleText, VehicleView
from .px4 import VehicleStatus
from .session import DEFAULT_COMPONENT_ID, DEFAULT_SYSTEM_ID, Session
from .state import StateAssembler
from .tlog import TlogReplayTransport, TlogWriter, iter_tlog
from .transport import TcpTransport, Transport, UdpTransport, open_transport
from .url import LinkUrl, parse_url

__all__ = [
    "CommandDenied", "CommandTimeout", "ConfirmationTimeout", "LinkError", "LinkUrlError", "StreamError",
    "TransportError", "VehicleTimeout", "LinkStats", "VehicleStatus", "Session", "StateEvent", "VehicleLink",
    "VehicleText", "VehicleView", "LinkCounters",
    "DEFAULT_SYSTEM_ID", "DEFAULT_COMPONENT_ID", "StateAssembler", "TlogReplayTransport", "TlogWriter",
    "iter_tlog", "TcpTransport", "Transport", "UdpTransport", "open_transport", "LinkUrl", "parse_url",
]
