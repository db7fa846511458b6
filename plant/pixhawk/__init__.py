"""The software Pixhawk: a MAVLink vehicle that behaves like PX4 towards an offboard computer, so CI needs no
hardware. Its parts: the vehicle (``vehicle``), its commands (``commands``), parameters (``params``), telemetry
streams (``streams``), the modes it flies itself (``nav``), the EKF2 stand-in (``estimator``), what it knows of
its airframe (``airframe``) and the lockstep loop that runs it against the plant (``runner``)."""
