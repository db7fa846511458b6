"""The software Pixhawk: a MAVLink vehicle that behaves like PX4 towards an offboard computer, so CI needs no
hardware. Its parts each own their state (``vehicle`` wires them): the commander (``commander``: arming, modes,
failsafes), the flight stack tick (``flight``) with the land detector (``land_detector``) and the modes it flies
itself (``nav``), the EKF2 stand-in (``estimator``), the parameters (``params``), the HIL link to the plant
(``hil_peer``), what it knows of its airframe (``airframe``), and its MAVLink face (``mavlink_face``: commands,
parameter protocol, actuator setpoints, telemetry streams); the lockstep loop that runs it against the plant is
``runner``."""
