// Scenarios and diagnostics shared by the core tests.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner_test {

// The paper's Sec. V scenario (the Scenario defaults) with free start and end (the paper's Remark).
inline uav_relay_planner::Scenario paper_free(double horizon_s, double slot_s) {
  uav_relay_planner::Scenario s;
  s.start.reset();
  s.end.reset();
  s.horizon_s = horizon_s;
  s.slot_s = slot_s;
  return s;
}

#ifdef UAV_RELAY_PLANNER_SOURCE_DIR
// config/<name> of the source tree, loaded with `--set`-style overrides (InputError as the loader's).
inline uav_relay_planner::Scenario config_scenario(const std::string& name, const std::vector<std::string>& overrides = {}) {
  uav_relay_planner::Scenario s;
  uav_relay_planner::PlannerOptions o;
  uav_relay_planner::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + name, s, o, overrides);
  return s;
}
#endif

// One line on a result, for assertion messages.
inline std::string describe(const uav_relay_planner::SolveResult& r) {
  return "status " + uav_relay_planner::to_string(r.status) + ", avg " +
         std::to_string(r.evaluation.avg_secrecy_rate_bps_hz) + " bits/s/Hz, max violation " +
         std::to_string(r.evaluation.max_violation) + " (" + r.evaluation.violations.worst() +
         "), message: " + r.message;
}

}  // namespace uav_relay_planner_test
