# The simulated relay's state at one replay instant (relay_sim_node ~state).
std_msgs/Header header             # stamp: the ROS time of this state and of the map -> base_link
                                   # transform sent with it; frame_id: the world frame
time plan_stamp                    # header.stamp of the plan being replayed (its mission start)
time mission_time                  # plan_stamp + t_s: the stamp of the Path / trajectory point the UAV is at
int32 slots                        # N of that plan
int32 slot                         # current slot, 0-based (the paper's slot slot+1)
float64 t_s                        # mission time being replayed [s], in [0, the plan's duration]
float64 time_scale                 # replay speed (mission seconds per ROS second)
bool finished                      # the replay reached the end of the mission (loop false)
geometry_msgs/Point position       # UAV position at t_s [m], linear between the flown path's waypoints
float64 heading_rad                # direction of motion [rad], ENU (0 = east, counter-clockwise)
float64 source_power_w             # the current slot's schedule [W] (0 after the last slot)
float64 relay_power_w
float64 rate_relay                 # the current slot's rates [bits/s/Hz]
float64 rate_bob
float64 rate_eve
float64 secrecy_rate_bps_hz        # rate_bob - rate_eve, the slot's term of the secrecy rate (may be < 0)
# Accumulated since the mission start (the integrals of the rates over the replayed time):
float64 received_bits_per_hz       # sent by Alice to the relay [bits/Hz]
float64 buffer_bits_per_hz         # received but not yet forwarded to Bob [bits/Hz]
float64 secrecy_bits_per_hz        # forwarded to Bob minus leaked to the strongest eve [bits/Hz]
float64 buffer_bits                # the same times the plan's bandwidth_hz [bits]; 0 without one
float64 secrecy_bits
# The simulated vehicle (relay_sim ~mode vehicle: a point mass tracking the plan's flight reference
# in wind, flight/vehicle_sim.h; in ~mode replay the position above is the plan's and these are 0).
string mode                        # vehicle | replay
geometry_msgs/Point reference_position  # the flight reference at t_s [m]
geometry_msgs/Vector3 velocity_mps # the vehicle's ground velocity [m/s]
geometry_msgs/Vector3 wind_mps     # the wind it flies in [m/s]
float64 tracking_error_m           # |position - reference_position| [m]
float64 max_tracking_error_m       # worst since the mission start [m]
# Realized: the plan's powers sent from the actual positions, each slot's rates averaged over its
# window of the flight clock, and both causality chains on those rates (the relay forwards at
# most what it actually holds), since the mission start [bits/Hz]:
float64 realized_rate_relay            # the current slot's powers at the actual position now [bits/s/Hz]
float64 realized_rate_bob
float64 realized_rate_eve              # the strongest eve's (nominal positions)
float64 realized_secrecy_bits_per_hz
float64 planned_secrecy_bits_per_hz    # the plan's own over the same (partly) flown windows
float64 realized_ratio                 # realized / planned (1 while planned is 0)
float64 bob_shortfall_bits_per_hz      # Bob's realized rate the relay's buffer could not fill
# The same chains since the running plan's stamp, in the core's unit (sums of per-slot rates;
# times slot_s for bits/Hz), for a replan from the vehicle's actual state (planner ~replan
# from_vehicle, the closed loop): received by the relay, forwarded to Bob, heard by each eve.
float64 plan_realized_received
float64 plan_realized_delivered
float64[] plan_realized_eve_information
# Propulsion (vehicle mode): the vehicle profile's power model (model/propulsion.h) at the
# vehicle's airspeed |velocity - wind|, integrated over the flight so far.
float64 propulsion_power_w         # now [W]
float64 energy_used_j              # since the mission start [J]
float64 planned_energy_j           # the plan's propulsion_energy_j, for the whole flight [J]
