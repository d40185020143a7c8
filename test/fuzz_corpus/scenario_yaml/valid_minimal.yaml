slot_s: 4
