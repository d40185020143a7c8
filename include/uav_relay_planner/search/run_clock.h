// The run's clock: solver.time_limit_s counts from the start of a plan_relay() run and covers every
// phase (OMPL path planning, every start, every portfolio member); stop_requested cancels.
#pragma once

#include <algorithm>
#include <chrono>

#include "uav_relay_planner/model/planner_options.h"

namespace uav_relay_planner {

class RunClock {
 public:
  explicit RunClock(const PlannerOptions& options) : options_(options), began_(std::chrono::steady_clock::now()) {}
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - began_).count(); }
  bool cancelled() const { return options_.stop_requested && options_.stop_requested(); }
  bool expired() const { return options_.time_limit_s > 0.0 && elapsed_s() >= options_.time_limit_s; }
  bool should_stop() const { return cancelled() || expired(); }
  // The options for the next phase: the time left (never 0, which would mean no limit).
  PlannerOptions remaining(const PlannerOptions& options) const {
    PlannerOptions o = options;
    if (o.time_limit_s > 0.0) o.time_limit_s = std::max(1e-9, options_.time_limit_s - elapsed_s());
    return o;
  }

 private:
  PlannerOptions options_;  // a copy: the clock may outlive the caller's options
  std::chrono::steady_clock::time_point began_;
};

}  // namespace uav_relay_planner
