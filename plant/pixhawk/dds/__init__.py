"""The software Pixhawk's second face: PX4 v1.15+ over uXRCE-DDS (``unicontrol-plant --dds``), beside the MAVLink
face (:mod:`plant.pixhawk.mavlink_face`) and calling the same parts (commander, flight stack, estimator).

==============  =========================================================================================
module          what
==============  =========================================================================================
``face``        ``DdsFace``: participant, PX4's side of the bridge (px4dds), the WaitSet, samples in
                write order, the lockstep runner's hooks; ``DdsConfig``
``options``     ``unicontrol-plant``'s ``--dds`` options → DdsConfig
``intake``      OffboardControlMode → offboard signal; ActuatorMotors/Servos (direct_actuator) and
                VehicleThrust/TorqueSetpoint (thrust_and_torque) → outputs; lockstep grants
``allocator``   PX4's control allocation (effectiveness, pseudo-inverse normalisation, thrust curve)
``commands``    VehicleCommand → commander → VehicleCommandAck
``telemetry``   VehicleOdometry, VehicleStatus, VehicleControlMode, VehicleLandDetected: content and timing
``status``      the commander's state as VehicleStatus / VehicleControlMode fields (pure)
``codec``       the per-period VehicleOdometry write without Cyclone's slow generic serializer
``stats``       counters (``STATS`` → ``dds``)
==============  =========================================================================================

Each module docstring names the PX4-Autopilot source it follows. Contract with the offboard side:
.dev/DDS-CONTRACT.md. (Nothing is imported here: cyclonedds loads only when a DDS face is made.)
"""
