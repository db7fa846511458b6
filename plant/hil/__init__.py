"""The PX4 HIL exchange (``bridge``): the plant as PX4's simulator — HIL_SENSOR, HIL_GPS, HIL_STATE_QUATERNION
out, HIL_ACTUATOR_CONTROLS in — for PX4 SITL over TCP or a Pixhawk in HITL over serial, and for the software
Pixhawk in process."""
