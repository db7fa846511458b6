"""Sect. 4 of the paper: actuator models and control allocation, one module per airframe — pure math.

    alloc = make_allocator(airframe)          # by airframe.kind
    res = alloc.allocate(f_c, m_c, v_b, dt)   # AllocationResult (signals in airframe.outputs order)
    B = alloc.effectiveness_matrix()          # the one effectiveness of that airframe, 4×n

See :mod:`.base` for the variables, the per-step sequence and the normalisation, :mod:`.desaturation`
for the limit strategy, :mod:`.actuators` for Eq. (58)–(62) and the slipstream filter.
"""

from __future__ import annotations

from ..airframe import Airframe
from .agile_fixed_wing import AgileFixedWingAllocator
from .base import AllocationResult, Allocator, OperatingPoint
from .desaturation import DEFAULT_AXIS_PRIORITY
from .flapping_wing import FlappingWingAllocator
from .quadrotor import QuadrotorAllocator
from .tailsitter import TailsitterAllocator
from .tilt_wing import TiltWingAllocator

ALLOCATORS: dict[str, type[Allocator]] = {
    "quadrotor": QuadrotorAllocator,
    "agile_fixed_wing": AgileFixedWingAllocator,
    "tailsitter": TailsitterAllocator,
    "flapping_wing": FlappingWingAllocator,
    "tilt_wing": TiltWingAllocator,
}


def make_allocator(airframe: Airframe, **options) -> Allocator:
    """The allocator for ``airframe.kind`` (options: ``axis_priority``; tilt-wing also ``weights``,
    ``regularization``; agile fixed-wing ``raise_thrust``)."""
    try:
        cls = ALLOCATORS[airframe.kind]
    except KeyError:
        raise ValueError(f"{airframe.source_path}: no allocator for airframe kind {airframe.kind!r}") from None
    return cls(airframe, **options)


__all__ = ["make_allocator", "ALLOCATORS", "Allocator", "AllocationResult", "OperatingPoint",
           "DEFAULT_AXIS_PRIORITY", "QuadrotorAllocator", "AgileFixedWingAllocator", "TailsitterAllocator",
           "FlappingWingAllocator", "TiltWingAllocator"]
