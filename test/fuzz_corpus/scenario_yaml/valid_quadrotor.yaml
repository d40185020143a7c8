# The paper's scene (config/paper.yaml) flown by a quadrotor that can really fly it: 15 m/s,
# 4 m/s^2, 1 rad/s of yaw, leaving the start at rest and stopping at the end. The paper's own
# plan (config/paper.yaml: 50 m/s, no acceleration limit) asks for about 9.6 g; this one is a
# flight. Units are in the key names; the vehicle block is the vehicle profile (README).

alice: [0, 0, 0]            # source Alice [x, y, z] in m
bob: [2000, 0, 0]           # legitimate receiver Bob [x, y, z] in m
eves:                       # eavesdroppers [[x, y, z], ...] in m
  - [1000, 100, 0]
altitude_m: 100             # flight altitude H in m
horizon_s: 120              # mission length T in s (1600 m at 15 m/s needs 107 s; some slack to hover)
slot_s: 0.5                 # slot length dt in s; N = 240 slots
max_speed_mps: 15           # cruise speed limit in m/s
max_accel_mps2: 4           # acceleration limit in m/s^2 (second differences of the flown path)
start: [200, -100]          # UAV initial point [x, y] in m
end: [1800, -100]           # UAV final point [x, y] in m
source_power_dbm: 10        # Alice's average power budget Ps in dBm
relay_power_dbm: 10         # the relay's average power budget Pr in dBm
ref_snr_db: 80              # beta0 / sigma^2 at 1 m with power in W, in dB
bandwidth_hz: 2.0e+7        # 20 MHz, only to report secrecy bits

vehicle:
  start_velocity_mps: [0, 0]  # at rest at the start
  end_at_rest: true           # and at the end
  max_yaw_rate_radps: 1.0     # yaw-rate limit of the reference
  max_climb_rate_mps: 3.0     # vertical speed of a climb to altitude_m
  yaw_policy: motion          # heading of the velocity, held below yaw_hold_speed_mps
  yaw_hold_speed_mps: 0.5
  setpoint_rate_hz: 50        # reference and setpoint rate
