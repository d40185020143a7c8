alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
no_fly_zones:
  - {center: [700, -20], radius_m: 120}
  - {vertices: [[1200, -200], [1400, -200], [1400, 60], [1200, 60]]}
clearance_m: 20
flight_area: {min_x: -500, max_x: 2500, min_y: -1000, max_y: 1000}
initial_path: {planner: prmstar, time_budget_s: 1.0, max_iterations: 100, seed: 4294967295, simplify_time_s: 0}
