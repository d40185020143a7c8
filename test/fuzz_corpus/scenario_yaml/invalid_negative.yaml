alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
horizon_s: -5
max_speed_mps: 0
