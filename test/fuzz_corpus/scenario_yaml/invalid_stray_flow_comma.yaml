, 0]
eves: [[1000, 100, 0]]
horizon_s: 2001
slot_s: 0.1
