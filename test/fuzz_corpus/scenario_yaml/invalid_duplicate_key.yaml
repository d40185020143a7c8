slot_s: 0.5
slot_s: 1.0
