// PlannerOptions validation and PlanMode names (planner.h).
#include <cmath>
#include <cstdio>
#include <string>

#include "uav_relay_planner/planner.h"

#include "uav_relay_planner/format.h"

namespace uav_relay_planner {
namespace {

constexpr int kMaxIterationCap = 100000;
constexpr int kMaxStarts = 16;

std::string num(double v) { return format_number(v); }

void require_count(const std::string& name, int v) {
  if (v < 1 || v > kMaxIterationCap) {
    throw InputError("solver." + name + ": must be an integer in [1, " + std::to_string(kMaxIterationCap) +
                     "] (got " + std::to_string(v) + ")");
  }
}

void require_tolerance(const std::string& name, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("solver." + name + ": must be a finite number > 0 (got " + num(v) + ")");
  }
}

}  // namespace

void validate(const PlannerOptions& o) {
  require_count("max_outer_iterations", o.max_outer_iterations);
  require_count("max_inner_iterations", o.max_inner_iterations);
  require_count("inner_iterations_per_outer", o.inner_iterations_per_outer);
  require_tolerance("relative_tolerance", o.relative_tolerance);
  require_count("ipopt_max_iterations", o.ipopt_max_iterations);
  if (o.starts < 0 || o.starts > kMaxStarts)
    throw InputError("solver.starts: must be an integer in [0, " + std::to_string(kMaxStarts) + "], 0 = automatic (got " +
                     std::to_string(o.starts) + ")");
  require_tolerance("ipopt_tolerance", o.ipopt_tolerance);
  if (o.ipopt_print_level < 0 || o.ipopt_print_level > 12) {
    throw InputError("solver.ipopt_print_level: must be an integer in [0, 12] (got " +
                     std::to_string(o.ipopt_print_level) + ")");
  }
  if (!std::isfinite(o.time_limit_s) || o.time_limit_s < 0.0) {
    throw InputError("solver.time_limit_s: must be a finite number >= 0, 0 = no limit (got " +
                     num(o.time_limit_s) + ")");
  }
  validate(o.initial_path);
}

std::string to_string(PlanMode mode) {
  switch (mode) {
    case PlanMode::kAlternating: return "ao";
    case PlanMode::kTrajectory: return "trajectory";
    case PlanMode::kPower: return "power";
    case PlanMode::kStatic: return "static";
    case PlanMode::kFerry: return "ferry";
    case PlanMode::kJoint: return "joint";
    case PlanMode::kBest: return "best";
  }
  return "unknown";
}

PlanMode parse_plan_mode(const std::string& name) {
  if (name == "ao") return PlanMode::kAlternating;
  if (name == "trajectory") return PlanMode::kTrajectory;
  if (name == "power") return PlanMode::kPower;
  if (name == "static") return PlanMode::kStatic;
  if (name == "ferry") return PlanMode::kFerry;
  if (name == "joint") return PlanMode::kJoint;
  if (name == "best") return PlanMode::kBest;
  throw InputError("mode: unknown plan mode '" + name + "' (valid: best, ao, trajectory, power, static, ferry, joint)");
}

}  // namespace uav_relay_planner
