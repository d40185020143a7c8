horizon_s: 1.0e+300
slot_s: 1.0e-300
