#include "uav_relay_planner/families/subproblem.h"

namespace uav_relay_planner {

const char* to_string(Subproblem subproblem) {
  switch (subproblem) {
    case Subproblem::kPower: return "power";
    case Subproblem::kTrajectory: return "trajectory";
    case Subproblem::kJoint: return "joint";
  }
  return "unknown";
}

}  // namespace uav_relay_planner
