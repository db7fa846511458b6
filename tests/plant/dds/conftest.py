"""Every Cyclone participant of these tests stays on 127.0.0.1 (px4dds.config's loopback configuration, also for
one created without open_participant)."""
import os

from px4dds.config import loopback_uri

os.environ["CYCLONEDDS_URI"] = loopback_uri()
