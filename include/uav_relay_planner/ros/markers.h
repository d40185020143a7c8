// The rviz view of a plan (planner_node's latched ~markers), kept apart from the message
// conversions: Alice, Bob, the eves (labelled), start / end, the no-fly zones (prisms and
// clearance rings), the trajectory coloured by relay power, and a legend of those colours.
#pragma once

#include <visualization_msgs/MarkerArray.h>

#include "uav_relay_planner/RelayPlan.h"

namespace uav_relay_planner {
namespace ros_bridge {

// Relay power colours: blue (0) -> green (half) -> red (the plan's largest relay power).
// Namespaces: nodes, labels, endpoints, no_fly_zones, no_fly_clearance, trajectory, legend.
// Starts with a DELETEALL so older markers disappear.
visualization_msgs::MarkerArray to_marker_array(const RelayPlan& plan);

}  // namespace ros_bridge
}  // namespace uav_relay_planner
