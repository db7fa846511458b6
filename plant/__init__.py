"""unicontrol plant: the JSBSim plant bridge (physics, sensors, wind), the PX4 HIL exchange and the
software Pixhawk. It never imports ``unicontrol_offboard``: it is the real world, not the controller's
model of it. Its MAVLink I/O (URLs, transports, frame parser, codec) is :mod:`mavio`'s, shared with the
offboard link."""
