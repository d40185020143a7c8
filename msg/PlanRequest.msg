# A planning request (interface v2): embedded in the PlanRelay service request and the PlanRelay
# action goal. The scene (Alice, Bob, the eves) is always sent; every other setting is the planner
# node's (its ~scenario parameters, re-read for every request) unless the request says otherwise,
# through `start` / `end`, `mode` or `overrides`. No field uses a magic value such as "0 = default".
# Invalid input is answered with success = false and a message naming the field and the rule.

# Where the UAV starts / ends (the `start` and `end` fields).
uint8 ENDPOINT_DEFAULT=0   # as the node's ~scenario/start (~scenario/end) says
uint8 ENDPOINT_FREE=1      # anywhere (the planner chooses)
uint8 ENDPOINT_FIXED=2     # at start_point / end_point (x, y)
uint8 ENDPOINT_CURRENT=3   # start only: where the UAV is, from tf (planner ~base_frame in
                           # header.frame_id) at header.stamp

# Plan modes (the `mode` field); MODE_DEFAULT takes the node's ~mode. (ROS allows no comment on a
# string constant's line.) best: the best feasible plan of a portfolio of the modes below (the
# core's default); ao: power DC and trajectory SCP in turn (paper Algorithm 1);
# trajectory: SCP with the equal initial power kept (paper Sec. V-A); power: DC power allocation on
# the initial trajectory; static: the best fixed hover point (baseline; ignores start / end);
# ferry: hover over Alice, fly to Bob, hover over Bob (baseline; ignores start / end); joint: AO,
# then the full nonconvex problem from the AO plan, the better one wins.
string MODE_DEFAULT=
string MODE_BEST=best
string MODE_AO=ao
string MODE_TRAJECTORY=trajectory
string MODE_POWER=power
string MODE_STATIC=static
string MODE_FERRY=ferry
string MODE_JOINT=joint

std_msgs/Header header             # frame_id: the frame of every point below ("" = the planner's
                                   # ~world_frame; another frame is refused); stamp: the time the
                                   # request refers to (tf lookup of ENDPOINT_CURRENT); 0 = now
time mission_start                 # when slot 0 begins; the plan and its Path / trajectory are
                                   # stamped with it; 0 = header.stamp (after its 0 = now rule);
                                   # must lie within one day (86400 s) of the planner's clock
geometry_msgs/Point alice          # source [m]
geometry_msgs/Point bob            # legitimate receiver [m]
geometry_msgs/Point[] eves         # eavesdroppers [m], 1 to 16
float64[] eve_uncertainty_radius_m # per eve, the radius [m] of the horizontal disk around its
                                   # estimate where it may be (plans maximise the guaranteed rate);
                                   # empty = every eve exactly where given
uint8 start                        # ENDPOINT_DEFAULT | ENDPOINT_FREE | ENDPOINT_FIXED | ENDPOINT_CURRENT
geometry_msgs/Point start_point    # for ENDPOINT_FIXED [m]; z is ignored
uint8 end                          # ENDPOINT_DEFAULT | ENDPOINT_FREE | ENDPOINT_FIXED
geometry_msgs/Point end_point      # for ENDPOINT_FIXED [m]; z is ignored
string mode                        # one of the MODE_* names
# Any other scenario or solver key, one `key: value` YAML line each, applied in order on top of the
# node's scenario exactly like `relay_plan --set key=value` (dotted keys reach nested settings):
#   "slot_s: 4", "source_power_dbm: 0", "clearance_m: 0", "bandwidth_hz: 1e6", "solver.starts: 3",
#   "solver.time_limit_s: 20", "no_fly_zones: [{center: [1000, 0], radius_m: 150}]",
#   "flight_area: null", "initial_path.seed: 7". alice, bob, eves, start and end are fields above
#   and cannot be overridden here.
string[] overrides
