alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
horizon_s: 1.0e+300
slot_s: 1.0e-300
