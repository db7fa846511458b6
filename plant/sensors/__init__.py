"""The plant's sensors: IMU, magnetometer, barometer, differential pressure and GPS (``models``), read from the
physics' true state with noise, bias and latency as a real board's."""
