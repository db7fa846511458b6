"""Sect. 3 of the paper: position, force and attitude controllers — pure math, no I/O."""

from .controller import UnifiedController
from .types import ControlOutput, NonFiniteInputError, Reference, State

__all__ = ["UnifiedController", "State", "Reference", "ControlOutput", "NonFiniteInputError"]
