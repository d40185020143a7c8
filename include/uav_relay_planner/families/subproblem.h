// The three subproblems a planning step solves around the current plan, in the order of the
// paper's Algorithm 1 (power, then trajectory) and then the joint NLP. The constraint families
// add their rows per subproblem (family.h) and PlanSearch steps one of them (search/plan_search.h).
#pragma once

namespace uav_relay_planner {

enum class Subproblem { kPower, kTrajectory, kJoint };

// The number of subproblems, for per-subproblem state indexed by subproblem_index().
constexpr int kSubproblemCount = 3;
constexpr int subproblem_index(Subproblem subproblem) { return static_cast<int>(subproblem); }

// "power", "trajectory", "joint": the stage name of a history row.
const char* to_string(Subproblem subproblem);

}  // namespace uav_relay_planner
