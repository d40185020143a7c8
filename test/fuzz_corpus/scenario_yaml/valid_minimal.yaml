alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
slot_s: 4
