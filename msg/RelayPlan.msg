# A secure relay plan: the UAV position and the powers in every slot, with its evaluation and the
# scenario it was planned for. Slot n (0-based; the paper's slot n+1) is centred at
# t = (n + 0.5) * slot_s after the mission start (header.stamp).

# Values of `status` (ROS allows no comment on a string constant's line): converged: the relative
# improvement fell below the tolerance; max_iterations / time_limit: a cap was reached, the plan is
# the best feasible iterate; solver_failure: a subproblem failed, the plan is the last feasible
# iterate; cancelled: the caller stopped the solve; infeasible: no feasible plan was found.
string STATUS_CONVERGED=converged
string STATUS_MAX_ITERATIONS=max_iterations
string STATUS_TIME_LIMIT=time_limit
string STATUS_SOLVER_FAILURE=solver_failure
string STATUS_CANCELLED=cancelled
string STATUS_INFEASIBLE=infeasible

std_msgs/Header header             # frame_id: the world frame (REP-103 ENU: x east, y north, z up);
                                   # stamp: the mission start (the request's mission_start)
time planned_at                    # when the solve began
float64 valid_from_s               # mission time from which this plan is to be flown [s]: a replan
                                   # of a running mission (same stamp) takes over from there; 0 = all of it
string plan_stage                  # "" = a fresh plan; a replan of a running mission (anytime,
                                   # replanner.h): "first" = the first plan for its splice (a short
                                   # AO, published at once), "improved" = a better plan for the same
                                   # splice (the full mode), published while the splice is ahead;
                                   # "segment" = a closed-loop segment
time continues                     # a segment (a closed-loop replan from the vehicle's actual state,
                                   # flight/resume.h): the stamp of the plan it takes over from, at
                                   # this plan's own stamp; zero = none
# Where the horizon starts in a mission under way (model/initial_state.h): a segment, or a plan
# from ENDPOINT_CURRENT under an acceleration limit. false = from rest with empty buffers.
bool has_initial_state
float64 initial_elapsed_s          # mission time flown before this plan's stamp [s]
float64 initial_relay_received     # information so far, in the core's unit (sums of per-slot
float64 initial_relay_buffer       # rates, bits/s/Hz; times slot_s for bits/Hz): received by the
float64[] initial_eve_information  # relay, held by it for Bob, and heard by each eve
float64 initial_source_energy_j    # transmit energy spent so far [J]
float64 initial_relay_energy_j
float64 initial_propulsion_energy_j  # propulsion energy used so far [J] (a battery budget counts it)
string mode                        # the mode that planned it (PlanRequest's MODE_*); modes: best | ao | trajectory | power | static | ferry | joint

# The scenario.
geometry_msgs/Point alice          # source [m]
geometry_msgs/Point bob            # legitimate receiver [m]
geometry_msgs/Point[] eves         # eavesdroppers [m]
float64[] eve_uncertainty_radius_m # per eve, its uncertainty disk radius [m]; empty = every eve exact
float64 altitude_m                 # UAV flight altitude [m]
float64 horizon_s                  # mission length T [s]
float64 slot_s                     # slot length [s]; N = positions.size()
float64 max_speed_mps              # UAV speed limit [m/s]
bool fixed_start                   # the UAV's initial point is fixed at start (x, y)
geometry_msgs/Point start
bool fixed_end                     # the UAV's final point is fixed at end (x, y)
geometry_msgs/Point end
float64 source_power_dbm           # average power budgets [dBm]
float64 relay_power_dbm
float64 ref_snr_db                 # beta0 / sigma^2 at 1 m with power in W [dB]
float64 bandwidth_hz               # only to report secrecy bits; 0 = none
KeepOutZone[] no_fly_zones           # airspace the plan keeps out of
float64 clearance_m                # margin kept from every zone [m]
bool has_flight_area               # the plan stays inside flight_area_min .. flight_area_max
geometry_msgs/Point flight_area_min
geometry_msgs/Point flight_area_max
float64 max_accel_mps2             # the acceleration limit it was planned with [m/s^2]; 0 = none
bool has_energy_budget             # planned under a battery budget (families/energy.cpp): the
float64 max_energy_j               # flown path's propulsion energy at most max_energy_j -
float64 energy_reserve_j           # energy_reserve_j [J] over the whole mission
string objective                   # what it maximises: secrecy_rate | secrecy_energy_efficiency

# The vehicle profile it was planned for (the scenario's `vehicle:` block, vehicle_profile.h), so a
# consumer can rebuild the flight reference (ros_bridge::reference_from_msg).
geometry_msgs/Vector3 start_velocity_mps  # velocity at a fixed start [m/s] (x, y; z unused, 0): the
                                   # UAV's for a plan from ENDPOINT_CURRENT, else the profile's
bool end_at_rest                   # the reference comes to rest at a fixed end
float64 max_yaw_rate_radps         # yaw-rate limit of the reference [rad/s]
float64 max_climb_rate_mps         # vertical speed of a climb to altitude_m [m/s]
string yaw_policy                  # motion | fixed | face_bob
float64 yaw_hold_speed_mps         # below it the motion policy holds its heading [m/s]
float64 fixed_yaw_rad              # the fixed policy's heading [rad], ENU (0 = +x)
float64 setpoint_rate_hz           # the rate ~trajectory and the setpoints are sampled at [Hz]
bool has_start_altitude            # the UAV starts at start_altitude_m, not altitude_m (a climb first)
float64 start_altitude_m           # its height at the start [m] (when has_start_altitude)
# Its propulsion model (vehicle.propulsion, model/propulsion.h): only the kind's parameters are used.
string propulsion                  # rotary_wing | fixed_wing
float64 rotary_wing_weight_n                       # W [N]
float64 rotary_wing_air_density_kg_m3              # rho [kg/m^3]
float64 rotary_wing_rotor_radius_m                 # R [m]
float64 rotary_wing_rotor_disc_area_m2             # A [m^2]
float64 rotary_wing_blade_angular_velocity_radps   # Omega [rad/s]
float64 rotary_wing_rotor_solidity                 # s
float64 rotary_wing_fuselage_drag_ratio            # d0
float64 rotary_wing_profile_drag_coefficient       # delta
float64 rotary_wing_induced_power_correction       # k
float64 fixed_wing_c1_kg_per_m                     # P = c1 V^3 + c2 / V
float64 fixed_wing_c2_kg_m3_per_s4
float64 fixed_wing_min_speed_mps                   # stall speed: slower moves cannot be flown [m/s]

# The schedule, one entry per slot.
geometry_msgs/Point[] positions    # UAV position [m] (z = altitude_m)
float64[] source_power_w           # Alice's transmit power [W] (0 in the last slot)
float64[] relay_power_w            # the relay's transmit power [W] (0 in the first slot)
float64[] rate_relay               # Alice -> relay rate [bits/s/Hz]
float64[] rate_bob                 # relay -> Bob rate [bits/s/Hz]
float64[] rate_eve                 # relay -> strongest eavesdropper rate [bits/s/Hz]

# Its evaluation and how it was found.
float64 avg_secrecy_rate_bps_hz    # average secrecy rate [bits/s/Hz]
float64 secrecy_rate_bits_per_hz   # sum over the slots [bits/Hz]
float64 secrecy_bits               # avg * bandwidth * T; 0 without a bandwidth
float64 avg_guaranteed_secrecy_rate_bps_hz  # each eve at its disk point nearest the UAV in every
                                   # slot (holds for any eves in the disks); = avg_secrecy_rate_bps_hz when all exact
bool feasible                      # every constraint holds (evaluator tolerance 1e-6)
float64 max_violation              # scaled worst constraint violation (see evaluator.h)
float64 no_fly_violation_m         # deepest incursion into a zone (inflated by clearance_m) [m]; 0 = clear
float64 worst_accel_mps2           # largest |q[n+1]-2q[n]+q[n-1]|/slot_s^2 of the flown path, fixed start and end included [m/s^2]
# The propulsion energy of the flown path (fixed start, every slot, fixed end): a move of length d
# costs P(d / slot_s) * slot_s. NaN where undefined (a fixed wing slower than its min speed; see
# propulsion_note). Reporting only.
float64 propulsion_energy_j        # [J]
float64 mean_propulsion_power_w    # energy / (moves * slot_s) [W]
float64 peak_propulsion_power_w    # [W]
float64 hover_power_w              # P(0) [W]; inf for a fixed wing
float64 secrecy_bits_per_hz_per_joule  # avg secrecy rate * horizon_s / energy [bits/Hz/J]
float64[] move_propulsion_power_w  # per move of the flown path [W]
string propulsion_note             # "" when the energy is defined, else why not
# The flight reference of this plan (flight/reference.h; all 0 for a plan without slots).
float64 reference_duration_s       # its length on the flight clock [s]
float64 reference_worst_speed_mps  # exact, over the whole curve
float64 reference_worst_accel_mps2 # exact, over the whole curve
float64 reference_worst_yaw_rate_radps      # of its samples at setpoint_rate_hz
float64 reference_start_speed_mps  # its speed at t = 0
float64 reference_avg_secrecy_rate_bps_hz   # the plan's powers at the reference's positions
float64 reference_secrecy_ratio    # reference / plan secrecy (1 when the plan's is 0)
string worst_constraint            # the worst constraint family, "" when nothing is violated
string status                      # one of the STATUS_* values above
string status_message              # detail of the status
int32 iterations                   # outer iterations completed
int32 ipopt_iterations             # summed over all subproblems
float64 solve_time_s
