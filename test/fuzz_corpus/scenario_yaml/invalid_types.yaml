alice: "0, 0, 0"
bob: [2000, 0]
eves: []
altitude_m: "100"
solver: {max_outer_iterations: 2.5, verbose: maybe, starts: 99999999999999999999}
