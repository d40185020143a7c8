horizon_s: 2001
slot_s: 0.1
