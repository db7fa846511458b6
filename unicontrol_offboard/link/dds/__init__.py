"""The offboard process's DDS vehicle link: PX4 v1.15+ over uXRCE-DDS on Cyclone DDS (issue 13).

:class:`DdsLink` implements :class:`~..interface.VehicleLink` as the MAVLink :class:`~..session.Session`
does; ``dds://DOMAIN/NAMESPACE?px4=1.16`` URLs (:mod:`.url`); the airframe's outputs in ActuatorMotors /
ActuatorServos (:mod:`.outputs`); our wrench in PX4's normalised thrust/torque (:mod:`.wrench`). Wire
types, topics, QoS and Cyclone configuration come from the neutral package ``px4dds``.
"""

from .errors import DdsCounters, DdsVehicleTimeout, MessageSetMismatch, UnsupportedVehicle
from .link import PRESTREAM_S, DdsLink
from .outputs import OutputMap, OutputMapError
from .url import DdsUrl, is_dds_url, parse_dds_url
from .wrench import WrenchNormalisation, WrenchOutputError, px4_rotor_parameters

__all__ = ["DdsLink", "DdsUrl", "DdsCounters", "DdsVehicleTimeout", "MessageSetMismatch", "UnsupportedVehicle",
           "OutputMap", "OutputMapError", "PRESTREAM_S", "WrenchNormalisation", "WrenchOutputError",
           "is_dds_url", "parse_dds_url", "px4_rotor_parameters"]
