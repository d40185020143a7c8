# The simulated relay's state at one replay instant (relay_sim_node ~state).
std_msgs/Header header             # stamp: the stamp of the world -> uav transform sent with it; frame_id: world
time plan_stamp                    # header.stamp of the plan being replayed
int32 slots                        # N of that plan
int32 slot                         # current slot, 0-based (the paper's slot slot+1)
float64 t_s                        # mission time being replayed [s], in [0, horizon_s]
float64 time_scale                 # replay speed (mission seconds per wall second)
bool finished                      # the replay reached the end of the mission (loop false)
geometry_msgs/Point position       # UAV position at t_s [m], interpolated between slot midpoints
float64 source_power_w             # the current slot's schedule [W]
float64 relay_power_w
float64 rate_relay                 # the current slot's rates [bits/s/Hz]
float64 rate_bob
float64 rate_eve
float64 secrecy_rate_bps_hz        # rate_bob - rate_eve, the slot's term of the secrecy rate (may be < 0)
