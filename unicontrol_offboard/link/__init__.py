"""The offboard computer's MAVLink link (pymavlink): one session over a :mod:`mavio` transport.

URLs, transports, frame parsing, tlogs and the codec are :mod:`mavio`'s (shared with the plant); here one
:class:`Session` speaks the protocol (:mod:`.session`, :mod:`.procedures`, :mod:`.actuators`), and
:mod:`.state` turns state messages into the controller's ``State``. See ``README.md`` in this directory.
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
from .px4 import VehicleStatus
from .session import DEFAULT_COMPONENT_ID, DEFAULT_SYSTEM_ID, Session, StateEvent
from .state import StateAssembler
from .stats import LinkStats

__all__ = [
    "CommandDenied", "CommandTimeout", "ConfirmationTimeout", "LinkError", "LinkUrlError", "StreamError",
    "TransportError", "VehicleTimeout", "LinkStats", "VehicleStatus", "Session", "StateEvent",
    "DEFAULT_SYSTEM_ID", "DEFAULT_COMPONENT_ID", "StateAssembler",
]
