alice: &origin [0, 0, 0]
bob: [2000, 0, 0]
eves: [*origin]
altitude_m: 1.0e+2
start: ~
end: [1.8e3, -100]
solver: ~
