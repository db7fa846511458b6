"""The DDS face's fast VehicleOdometry write gives the bytes Cyclone's own XCDR1 serializer gives, for the same
sample (so the wire is px4dds' layout, checked against PX4 in tests/px4dds/test_layouts.py)."""

from __future__ import annotations

import math
import random

from px4dds.types.messages import VehicleOdometry

from plant.pixhawk.dds.codec import OdometryWriter


class Capture:
    def write(self, sample):
        self.data = sample.serialize()


def test_fast_odometry_bytes_equal_cyclones():
    rng = random.Random(3)
    cap = Capture()
    w = OdometryWriter(cap, VehicleOdometry)
    for _ in range(50):
        f = [rng.uniform(-1e3, 1e3) for _ in range(22)]
        f[rng.randrange(22)] = math.nan
        args = dict(timestamp=rng.getrandbits(64), timestamp_sample=rng.getrandbits(64), pose_frame=1,
                    position=f[0:3], q=f[3:7], velocity_frame=rng.choice((1, 3)), velocity=f[7:10],
                    angular_velocity=f[10:13], position_variance=f[13:16], orientation_variance=f[16:19],
                    velocity_variance=f[19:22], reset_counter=rng.randrange(256), quality=rng.randrange(-128, 128))
        w.write(args["timestamp"], args["timestamp_sample"], 1, f[0:3], f[3:7], args["velocity_frame"], f[7:10],
                f[10:13], f[13:16], f[16:19], f[19:22], args["reset_counter"], args["quality"])
        assert cap.data == VehicleOdometry(**args).serialize()
    assert type(w.sample()) is VehicleOdometry and VehicleOdometry().serialize() != cap.data
