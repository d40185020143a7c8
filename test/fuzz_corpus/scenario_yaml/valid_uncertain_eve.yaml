alice: [0, 0, 0]
bob: [1800, 0, 0]
eves:
  - {position: [1550, -180, 0], uncertainty_radius_m: 100}
  - [900, 300, 0]
horizon_s: 20
slot_s: 2
max_speed_mps: 40
