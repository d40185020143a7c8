alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
max_accel_mps2: 4
vehicle: {start_velocity_mps: [1, .nan], yaw_policy: sideways, max_yaw_rate_radps: -1, start_altitude_m: 20, setpoint_rate_hz: 1e9, wheels: 4}
