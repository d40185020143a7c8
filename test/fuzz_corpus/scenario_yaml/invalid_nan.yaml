horizon_s: .nan
slot_s: .inf
