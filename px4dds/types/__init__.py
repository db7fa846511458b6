"""PX4 uORB messages as Cyclone DDS structs, grouped in per-release message sets."""
from px4dds.types.constants import (ArmingState, CmdResult, NavState, PoseFrame, VehicleCmd,
                                    VelocityFrame)
from px4dds.types.messages import DDS_PREFIX, dds_type_name
from px4dds.types.sets import IN, MESSAGE_SETS, OUT, SUPPORTED_SETS, MessageSet, TopicSpec

__all__ = ["ArmingState", "CmdResult", "NavState", "PoseFrame", "VehicleCmd", "VelocityFrame",
           "DDS_PREFIX", "dds_type_name", "IN", "OUT", "MESSAGE_SETS", "SUPPORTED_SETS",
           "MessageSet", "TopicSpec"]
