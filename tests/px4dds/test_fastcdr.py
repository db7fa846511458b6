"""px4dds.types.fastcdr decodes each fmu/in struct exactly as Cyclone's own decoder does (random samples, NaN
included; big endian and headerless data go to Cyclone's decoder)."""

from __future__ import annotations

import dataclasses
import math
import random

import pytest

from cyclonedds.idl import IdlStruct
from cyclonedds.idl._support import Endianness

from px4dds.types import fastcdr  # noqa: F401  (installs the fast decoders)
from px4dds.types import messages as m

GENERIC = IdlStruct.__dict__["deserialize"].__func__
STRUCTS = [m.OffboardControlMode, m.OffboardControlModeV114, m.ActuatorMotors, m.ActuatorServos8,
           m.ActuatorServos15, m.VehicleThrustSetpoint, m.VehicleTorqueSetpoint, m.VehicleCommand]


def _random(cls, rng):
    kw = {}
    for f in dataclasses.fields(cls):
        default = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
        if isinstance(default, list):
            kw[f.name] = [rng.choice((math.nan, rng.uniform(-2, 2))) for _ in default]
        elif isinstance(default, bool):
            kw[f.name] = rng.random() < 0.5
        elif isinstance(default, float):
            kw[f.name] = rng.uniform(-1e4, 1e4)
        else:
            bits = {"timestamp": 64, "timestamp_sample": 64, "command": 32, "reversible_flags": 16,
                    "source_component": 16}.get(f.name, 8)
            kw[f.name] = rng.getrandbits(bits)
    return cls(**kw)


@pytest.mark.parametrize("cls", STRUCTS, ids=lambda c: c.__name__)
def test_fast_decoder_matches_cyclones(cls):
    rng = random.Random(cls.__name__)
    for _ in range(40):
        data = _random(cls, rng).serialize()
        fast, slow = cls.deserialize(data), GENERIC(cls, data)
        assert type(fast) is cls and fast.serialize() == slow.serialize()


def test_other_encodings_take_cyclones_decoder():
    s = m.ActuatorMotors(timestamp=7, control=[0.5] * 12)
    big = s.serialize(endianness=Endianness.Big)
    assert m.ActuatorMotors.deserialize(big).timestamp == 7
