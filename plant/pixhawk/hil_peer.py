"""The software Pixhawk's end of the HIL exchange with :class:`plant.hil.bridge.HilBridge`, over an in-process link,
exactly as PX4 SITL is on TCP.

At start it sends a HEARTBEAT and asks for HIL_STATE_QUATERNION with SET_MESSAGE_INTERVAL. Then: HIL_STATE_QUATERNION
(the truth) goes to the estimator; HIL_GPS and HIL_SENSOR are kept as the raw sensors the telemetry forwards
(GPS_RAW_INT, HIGHRES_IMU, SCALED_PRESSURE); every HIL_SENSOR is one tick of the flight stack
(:meth:`plant.pixhawk.flight.FlightStack.tick`), answered at once with HIL_ACTUATOR_CONTROLS (lockstep flag set,
``mode`` with MAV_MODE_FLAG_SAFETY_ARMED when armed, the outputs in channels 1..16).
"""

from __future__ import annotations

from pymavlink.dialects.v20 import common as mavlink

from mavio.codec import constructor
from plant.pixhawk.estimator import TruthSample
from plant.pixhawk.mav_modes import base_mode

M = mavlink
_hil_actuators = constructor(M.MAVLink_hil_actuator_controls_message)
_SENSOR, _STATE, _GPS = (M.MAVLINK_MSG_ID_HIL_SENSOR, M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION,
                         M.MAVLINK_MSG_ID_HIL_GPS)


class HilPeer:
    def __init__(self, link, *, flight, commander, estimator, n_outputs: int):
        self._link, self._flight, self._commander, self._estimator = link, flight, commander, estimator
        self._pad16 = [0.0] * (16 - n_outputs)
        self._imu = self._gps = None
        link.handler = self.on_hil
        link.send(M.MAVLink_heartbeat_message(M.MAV_TYPE_GENERIC, M.MAV_AUTOPILOT_PX4, 0, 0, 0, 3))
        link.send(M.MAVLink_command_long_message(1, 0, M.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                 M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION, 1000, 0, 0, 0, 0, 0))

    @property
    def imu(self):
        """The last HIL_SENSOR (None before the first)."""
        return self._imu

    @property
    def gps(self):
        """The last HIL_GPS (None before the first)."""
        return self._gps

    def on_hil(self, msg) -> None:
        mid = msg.get_msgId()
        if mid == _SENSOR:
            self._imu = msg
            t = msg.time_usec
            outputs = self._flight.tick(t)
            c = self._commander
            self._link.send(_hil_actuators(t, outputs + self._pad16, base_mode(c.mode, c.armed),
                                           M.HIL_ACTUATOR_CONTROLS_FLAGS_LOCKSTEP))
        elif mid == _STATE:
            self._estimator.push(TruthSample(
                msg.time_usec, msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3,
                (msg.vx * 0.01, msg.vy * 0.01, msg.vz * 0.01), tuple(msg.attitude_quaternion),
                (msg.rollspeed, msg.pitchspeed, msg.yawspeed), msg.true_airspeed * 0.01))
        elif mid == _GPS:
            self._gps = msg
