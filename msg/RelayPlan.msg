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
string mode                        # the mode that planned it (PlanRequest's MODE_*); modes: best | ao | trajectory | power | static | ferry | joint

# The scenario it was planned for, whole: every key (to_yaml(), io/scenario_schema.h), solver and
# OMPL settings and, for a segment of a mission under way, its initial_state included. It loads as
# a scenario file (`relay_plan --config`); ros_bridge::scenario_from_msg() reads it, and a replan
# of this plan keeps every key and setting in it. The fields below repeat the geometry (for rviz
# and quick reading); scenario_yaml is what counts.
string scenario_yaml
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
KeepOutZone[] no_fly_zones         # airspace the plan keeps out of
float64 clearance_m                # margin kept from every zone [m]
bool has_flight_area               # the plan stays inside flight_area_min .. flight_area_max
geometry_msgs/Point flight_area_min
geometry_msgs/Point flight_area_max
bool has_bandwidth                 # a bandwidth was given (to report bits; relay_sim's bit counts)
float64 bandwidth_hz               # [Hz], when has_bandwidth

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
