start: [-100000, 0]
end: [100000, 0]
altitude_m: 1
alice: [0, 0, 5]
