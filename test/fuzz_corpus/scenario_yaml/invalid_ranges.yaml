alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
source_power_dbm: 61
relay_power_dbm: -1e9
ref_snr_db: 201
bandwidth_hz: -1
solver: {ipopt_print_level: 13, time_limit_s: -1, relative_tolerance: 0, starts: -1}
