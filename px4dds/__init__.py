"""px4dds: PX4's uXRCE-DDS wire types, topic names, QoS and Cyclone DDS configuration.

Neutral: imports neither unicontrol_offboard nor plant, so both the offboard DDS link and the
software Pixhawk's DDS face build on it. See px4dds/README.md for which PX4 tag each layout
comes from.
"""
