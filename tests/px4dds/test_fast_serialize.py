"""The setpoint structs' fast serialize (px4dds.types.messages._packed) gives Cyclone's own bytes."""
import random

import pytest
from cyclonedds.idl import IdlStruct

from px4dds.types import messages as m

NAN = float("nan")


@pytest.mark.parametrize("cls", [m.ActuatorMotors, m.ActuatorServos8, m.ActuatorServos15, m.OffboardControlMode,
                                 m.VehicleThrustSetpoint, m.VehicleTorqueSetpoint])
def test_same_bytes_as_cyclone(cls):
    rng = random.Random(7)
    for _ in range(40):
        kw = {}
        for name in cls.__annotations__:
            default = getattr(cls(), name)
            if isinstance(default, list):
                kw[name] = [rng.choice([NAN, rng.uniform(-2, 2), 0.0]) for _ in default]
            elif isinstance(default, bool):
                kw[name] = rng.random() < 0.5
            else:
                kw[name] = rng.randrange(0, 2 ** 16 if name == "reversible_flags" else 2 ** 63)
        sample = cls(**kw)
        assert sample.serialize() == IdlStruct.serialize(sample)
        assert cls.deserialize(sample.serialize()).serialize() == sample.serialize()
