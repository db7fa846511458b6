"""Keep every Cyclone DDS participant of these tests on 127.0.0.1 (also ones created without
px4dds.config.open_participant): CYCLONEDDS_URI is read when the first domain is created."""
import os

from px4dds.config import loopback_uri

os.environ["CYCLONEDDS_URI"] = loopback_uri()
