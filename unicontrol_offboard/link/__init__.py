"""The offboard computer's vehicle links: MAVLink (pymavlink) over a :mod:`mavio` transport, and uXRCE-DDS
(:mod:`.dds`, PX4 v1.15+).

URLs, transports, frame parsing, tlogs and the codec are :mod:`mavio`'s (shared with the plant). Here one
:class:`Session` speaks MAVLink, a facade over parts that own their state (:mod:`.session`: :mod:`.core`,
:mod:`.commands`, :mod:`.telemetry`, :mod:`.actuators`, :mod:`.texts`, :mod:`.action`, :mod:`.offboard`);
:mod:`.state` turns state messages into the controller's ``State``. :mod:`.interface` is what a flight needs
from any vehicle link (:class:`VehicleLink`); :mod:`.factory` opens the one a URL names. See ``README.md`` in
this directory.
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
from .interface import LinkCounters, StateEvent, VehicleLink, VehicleText, VehicleView
from .px4 import VehicleStatus
from .session import DEFAULT_COMPONENT_ID, DEFAULT_SYSTEM_ID, Session
from .state import StateAssembler
from .stats import LinkStats

__all__ = [
    "CommandDenied", "CommandTimeout", "ConfirmationTimeout", "LinkError", "LinkUrlError", "StreamError",
    "TransportError", "VehicleTimeout", "LinkStats", "VehicleStatus", "Session", "StateEvent", "VehicleLink",
    "VehicleText", "VehicleView", "LinkCounters", "DEFAULT_SYSTEM_ID", "DEFAULT_COMPONENT_ID", "StateAssembler",
]
