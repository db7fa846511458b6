"""The errors of the MAVLink I/O layer; both sides catch one family.

``LinkError`` is the base of every error a MAVLink link raises: the offboard link's own errors
(``unicontrol_offboard.link.errors``: VehicleTimeout, CommandDenied, …) derive from it too, so
``except LinkError`` there still catches a bad URL or a broken transport.
"""

from __future__ import annotations


class LinkError(Exception):
    """Base class of every error a MAVLink link raises."""


class LinkUrlError(LinkError, ValueError):
    """A connection URL that cannot be parsed; the message quotes it, says why and lists the forms."""


class TransportError(LinkError, OSError):
    """A byte transport that cannot be opened, or failed while in use; the message names the URL."""
