# objective: a name that is not one (InputError naming objective).
alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
objective: bits_per_joule
