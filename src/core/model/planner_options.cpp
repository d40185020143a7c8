// PlannerOptions and InitialPathOptions validation (planner_options.h).
#include <cmath>
#include <cstdio>
#include <string>

#include "uav_relay_planner/model/planner_options.h"

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"

namespace uav_relay_planner {
namespace {

constexpr int kMaxIterationCap = 100000;
constexpr int kMaxStarts = 16;

std::string num(double v) { return format_number(v); }

void require_count(const std::string& name, int v) {
  if (v < 1 || v > kMaxIterationCap) {
    throw InputError("solver." + name, "must be an integer in [1, " + std::to_string(kMaxIterationCap) +
                     "] (got " + std::to_string(v) + ")");
  }
}

void require_tolerance(const std::string& name, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("solver." + name, "must be a finite number > 0 (got " + num(v) + ")");
  }
}

}  // namespace

void validate(const InitialPathOptions& o) {
  auto fail = [](const std::string& field, const std::string& rule) {
    throw InputError("initial_path." + field, rule);
  };
  if (o.planner != "rrtstar" && o.planner != "prmstar") fail("planner", "must be rrtstar or prmstar (got \"" + o.planner + "\")");
  if (!std::isfinite(o.time_budget_s) || o.time_budget_s <= 0.0 || o.time_budget_s > 600.0)
    fail("time_budget_s", "must be a finite number in (0, 600] s (got " + format_number(o.time_budget_s) + ")");
  if (o.max_iterations < 1 || o.max_iterations > 10000000)
    fail("max_iterations", "must be an integer in [1, 10000000] (got " + std::to_string(o.max_iterations) + ")");
  if (!std::isfinite(o.simplify_time_s) || o.simplify_time_s < 0.0 || o.simplify_time_s > 60.0)
    fail("simplify_time_s", "must be a finite number in [0, 60] s (got " + format_number(o.simplify_time_s) + ")");
}

void validate(const PlannerOptions& o) {
  require_count("max_outer_iterations", o.max_outer_iterations);
  require_count("max_inner_iterations", o.max_inner_iterations);
  require_count("inner_iterations_per_outer", o.inner_iterations_per_outer);
  require_tolerance("relative_tolerance", o.relative_tolerance);
  require_count("ipopt_max_iterations", o.ipopt_max_iterations);
  if (o.starts < 0 || o.starts > kMaxStarts)
    throw InputError("solver.starts", "must be an integer in [0, " + std::to_string(kMaxStarts) + "], 0 = automatic (got " +
                     std::to_string(o.starts) + ")");
  require_tolerance("ipopt_tolerance", o.ipopt_tolerance);
  if (o.ipopt_print_level < 0 || o.ipopt_print_level > 12) {
    throw InputError("solver.ipopt_print_level", "must be an integer in [0, 12] (got " +
                     std::to_string(o.ipopt_print_level) + ")");
  }
  if (!std::isfinite(o.time_limit_s) || o.time_limit_s < 0.0) {
    throw InputError("solver.time_limit_s", "must be a finite number >= 0, 0 = no limit (got " +
                     num(o.time_limit_s) + ")");
  }
  validate(o.initial_path);
}

}  // namespace uav_relay_planner
