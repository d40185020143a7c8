# The paper's Sec. V scenario (config/paper.yaml) with three no-fly zones placed across the path
# the unconstrained AO optimum flies (hover over Alice, dash along y = -10 m, hover over Bob) and
# across the straight start -> end line (y = -100 m), so both the OMPL initial path and the
# optimised trajectory have to go around them. Units are in the key names.

alice: [0, 0, 0]
bob: [2000, 0, 0]
eves:
  - [1000, 100, 0]
altitude_m: 100
horizon_s: 100
slot_s: 0.5
max_speed_mps: 50
start: [200, -100]
end: [1800, -100]
source_power_dbm: 10
relay_power_dbm: 10
ref_snr_db: 80
bandwidth_hz: 2.0e+7

no_fly_zones:                   # vertical cylinders and convex prisms blocking the flight altitude
  - {center: [700, -20], radius_m: 120}                                # cylinder
  - {vertices: [[1200, -200], [1400, -200], [1400, 60], [1200, 60]]}   # rectangle, 200 m x 260 m
  - {center: [1000, -260], radius_m: 60}                               # cylinder
clearance_m: 20                 # margin kept from every zone in m
flight_area: {min_x: -500, max_x: 2500, min_y: -1000, max_y: 1000}     # the UAV stays in here

initial_path:                   # OMPL obstacle-free initial path (used whenever zones exist)
  planner: rrtstar              # rrtstar or prmstar
  time_budget_s: 5.0            # planning wall-time budget in s (a safety net)
  max_iterations: 3000          # planner iterations cap: the usual stop (with a seed: repeatable)
  seed: 1                       # RNG seed, 0 = random
  simplify_time_s: 0.1          # path simplification budget in s

solver:
  max_outer_iterations: 30
  max_inner_iterations: 30
  relative_tolerance: 1.0e-4
