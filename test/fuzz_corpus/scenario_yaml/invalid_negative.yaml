horizon_s: -5
max_speed_mps: 0
