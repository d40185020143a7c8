alice: [0, 0, 0]
no_such_key: 1
solver: {max_outer_iterations: 3, bogus: 2}
