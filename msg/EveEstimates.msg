# Eavesdropper position estimates (planner_node subscribes to ~eves). An estimate that moves any
# eve of the running mission farther than ~replan_distance_m, changes their number or changes an
# uncertainty radius by more than that replans the rest of the mission from the current slot, as
# a ~replan call does. The eve fields mean what they mean in PlanRequest.msg.
std_msgs/Header header             # frame_id: the planner's world frame ("" = it; another frame is refused)
geometry_msgs/Point[] eves         # the eves [m], 1 to 16
float64[] eve_uncertainty_radius_m # per eve, the radius [m] of the horizontal disk around its
                                   # estimate where it may be (a robust replan maximises the
                                   # guaranteed rate); empty = every eve exactly where given
