# The paper's Sec. V scenario (Wang, Chen, Li, "Joint Power and Trajectory Design for
# Physical-Layer Secrecy in the UAV-Aided Mobile Relaying System"), with slot_s = 0.5 s.
# Units are in the key names. alice, bob and eves are required (the scene is never defaulted);
# every other key is optional and keeps the built-in default (this scenario's value), except
# start/end, which are free when missing.

alice: [0, 0, 0]            # source Alice [x, y, z] in m
bob: [2000, 0, 0]           # legitimate receiver Bob [x, y, z] in m
eves:                       # eavesdroppers [[x, y, z], ...] in m (1 to 16 of them)
  - [1000, 100, 0]
altitude_m: 100             # fixed UAV flight altitude H in m (above every ground node)
horizon_s: 100              # mission length T in s
slot_s: 0.5                 # slot length dt in s; N = round(horizon_s / slot_s) = 200 slots
max_speed_mps: 50           # UAV maximum speed Vmax in m/s (max move per slot = Vmax * dt)
start: [200, -100]          # UAV initial point [x, y] in m (null = free)
end: [1800, -100]           # UAV final point [x, y] in m (null = free)
source_power_dbm: 10        # Alice's average power budget Ps in dBm
relay_power_dbm: 10         # the relay's average power budget Pr in dBm
ref_snr_db: 80              # reference SNR beta0 / sigma^2 at 1 m with power in W, in dB
bandwidth_hz: 2.0e+7        # channel bandwidth in Hz, only to report secrecy bits (20 MHz; null = none)

solver:
  max_outer_iterations: 30        # cap on alternating-optimisation (AO) iterations
  max_inner_iterations: 30        # cap on SCP / DC iterations in one stage
  inner_iterations_per_outer: 1   # SCP and DC steps taken per AO iteration
  relative_tolerance: 1.0e-4      # stop when the relative secrecy-rate gain falls below this
  ipopt_max_iterations: 500       # Ipopt iteration cap for one convex subproblem
  ipopt_tolerance: 1.0e-8         # Ipopt convergence tolerance for one subproblem
  ipopt_print_level: 0            # Ipopt output, 0 = silent .. 12 = everything
  time_limit_s: 0                 # wall-time limit in s, 0 = none (else best feasible plan so far)
  verbose: false                  # solver's own progress output on stderr
