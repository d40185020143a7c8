// One planning run's context, created once per plan_relay() (or replan()) run and handed to every
// strategy: its clock (options.time_limit_s counts from the run's start and covers every phase:
// OMPL path planning, every start, every portfolio member, the energy-efficiency stage), its
// cancellation (options.stop_requested, or a progress callback that answered false) and its
// progress callback. Copies share the clock and the cancellation; as_member() and with_progress()
// only change where progress rows go.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

class RunContext {
 public:
  // Starts the run's clock (time_limit_s and stop_requested are taken from `options`).
  explicit RunContext(const PlannerOptions& options, ProgressCallback progress = {});

  double elapsed_s() const;
  // options.stop_requested asked to stop, or someone sharing the run called cancel().
  bool cancelled() const;
  // The run's time limit (if any) has passed.
  bool expired() const;
  bool should_stop() const { return cancelled() || expired(); }
  // Stops every strategy of the run (a progress callback's false, a failed side-by-side start).
  void cancel() const;

  // Hands the row to the progress callback; a false answer cancels the run. Returns whether the
  // run goes on.
  bool report(const IterateRecord& row) const;
  const ProgressCallback& progress() const { return progress_; }

  // The same run with its progress rows handed to `progress` instead.
  RunContext with_progress(ProgressCallback progress) const;
  // The same run with its rows named by a portfolio member: "member", or "member: inner" for a
  // row already named (e.g. "coarse mesh: ao").
  RunContext as_member(const std::string& member) const;

 private:
  struct Run {
    std::chrono::steady_clock::time_point began;
    double time_limit_s = 0.0;  // 0 = none
    std::function<bool()> stop_requested;
    std::atomic<bool> cancelled{false};
  };
  RunContext(std::shared_ptr<Run> run, ProgressCallback progress)
      : run_(std::move(run)), progress_(std::move(progress)) {}

  std::shared_ptr<Run> run_;
  ProgressCallback progress_;
};

}  // namespace uav_relay_planner
