alice: [0, 0, 0]
bob: [2000, 0, 10]
eves: [[1000, 100, 0], [500, -80, 0], [1500, 300, 20.5]]
altitude_m: 150
horizon_s: 60
slot_s: 1
max_speed_mps: 40
start: [200, -100]
end: null
source_power_dbm: -20
relay_power_dbm: 30
ref_snr_db: 90
bandwidth_hz: null
solver: {max_outer_iterations: 5, max_inner_iterations: 3, inner_iterations_per_outer: 2, relative_tolerance: 1e-3, ipopt_max_iterations: 100, ipopt_tolerance: 1e-6, ipopt_print_level: 0, time_limit_s: 2.5, starts: 3, warm_start: false, verbose: true}
