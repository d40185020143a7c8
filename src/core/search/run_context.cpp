#include "uav_relay_planner/search/run_context.h"

namespace uav_relay_planner {

RunContext::RunContext(const PlannerOptions& options, ProgressCallback progress)
    : run_(std::make_shared<Run>()), progress_(std::move(progress)) {
  run_->began = std::chrono::steady_clock::now();
  run_->time_limit_s = options.time_limit_s;
  run_->stop_requested = options.stop_requested;
}

double RunContext::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - run_->began).count();
}

bool RunContext::cancelled() const {
  return run_->cancelled.load() || (run_->stop_requested && run_->stop_requested());
}

bool RunContext::expired() const { return run_->time_limit_s > 0.0 && elapsed_s() >= run_->time_limit_s; }

void RunContext::cancel() const { run_->cancelled = true; }

bool RunContext::report(const IterateRecord& row) const {
  if (progress_ && !progress_(row)) cancel();
  return !cancelled();
}

RunContext RunContext::with_progress(ProgressCallback progress) const { return RunContext(run_, std::move(progress)); }

RunContext RunContext::as_member(const std::string& member) const {
  if (!progress_) return *this;
  return with_progress([progress = progress_, member](const IterateRecord& rec) {
    IterateRecord row = rec;
    row.member = row.member.empty() ? member : member + ": " + row.member;
    return progress(row);
  });
}

}  // namespace uav_relay_planner
