alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
no_fly_zones:
  - {center: [700, .nan], radius_m: -1}
  - {vertices: [[0, 0], [1, 1]]}
  - {vertices: [[0, 0], [1, 0], [0, 1]], center: [0, 0]}
  - {radius_m: 5}
  - [1, 2]
clearance_m: -3
flight_area: {min_x: 10, max_x: -10, min_y: 0}
initial_path: {planner: astar, seed: -1, max_iterations: 0}
