# Eavesdropper position estimates (planner_node subscribes to ~eves). An estimate that moves any
# eve of the running mission farther than ~replan_distance_m (or changes their number) replans the
# rest of the mission from the current slot, as a ~replan call does.
std_msgs/Header header             # frame_id: the planner's world frame ("" = it; another frame is refused)
geometry_msgs/Point[] positions    # the eves [m], 1 to 16
float64[] uncertainty_radius_m     # empty, or one per position: horizontal radius of each estimate [m]
                                   # (for robust planning, issue 13; the nominal planner ignores it)
