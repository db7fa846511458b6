"""A fast writer for the one fmu/out topic the DDS face sends every control period: ``VehicleOdometry``.

Cyclone's Python serializer walks the struct field by field (about 60 µs per VehicleOdometry here, the largest
share of the face's work per period); the layout is fixed (``@final``, XCDR1, the offsets of PX4's generated
``ucdr_serialize_vehicle_odometry``, checked in tests/px4dds/test_layouts.py), so one ``struct.pack`` gives the
same bytes. The writer keeps one sample of px4dds' own struct and gives *that instance* a ``serialize`` that
returns the packed bytes: the topic, its type and the DataWriter stay px4dds' (tests/plant/dds/test_codec.py
compares the bytes with Cyclone's own serializer).
"""

from __future__ import annotations

import struct

CDR_LE = b"\x00\x01\x00\x00"  # XCDR1 (plain CDR), little endian: the encapsulation header
# timestamp, timestamp_sample, pose_frame, position[3], q[4], velocity_frame, velocity[3], angular_velocity[3],
# position/orientation/velocity_variance[3], reset_counter, quality — each aligned to its size (VehicleOdometry.msg)
ODOMETRY = struct.Struct("<QQB3x3f4fB3x3f3f3f3f3fBb")


class OdometryWriter:
    """``write(...)`` one VehicleOdometry through ``writer`` (a px4dds fmu/out DataWriter of ``idl``)."""

    def __init__(self, writer, idl):
        self._writer = writer
        self._sample = idl()
        self._bytes = b""
        self._sample.serialize = self._serialize  # this instance only: px4dds' class keeps Cyclone's codec

    def _serialize(self, buffer=None, endianness=None, use_version_2=None) -> bytes:
        return self._bytes

    def write(self, timestamp_us: int, sample_us: int, pose_frame: int, pos, q, velocity_frame: int, vel, omega,
              pos_var, att_var, vel_var, reset_counter: int, quality: int = 0) -> None:
        self._bytes = CDR_LE + ODOMETRY.pack(timestamp_us, sample_us, pose_frame, *pos, *q, velocity_frame, *vel,
                                             *omega, *pos_var, *att_var, *vel_var, reset_counter & 0xFF, quality)
        self._writer.write(self._sample)

    def sample(self):
        """What the last write sent, as px4dds' struct (Cyclone's decoder): for tests and diagnostics."""
        return type(self._sample).deserialize(self._bytes)
