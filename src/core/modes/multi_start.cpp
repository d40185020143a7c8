#include "uav_relay_planner/modes/multi_start.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/keep_moving.h"
#include "uav_relay_planner/starts/least_energy.h"

namespace uav_relay_planner {
namespace {

// No starting plan exists (e.g. no obstacle-free path): nothing to return but the reason.
// The plan stays empty (no slots).
SolveResult no_plan_result(const std::string& reason) {
  SolveResult r;
  r.status = SolveStatus::kInfeasible;
  r.message = reason;
  return r;
}

// The starts are independent solves: they run side by side, one thread per core at most (LDL^T
// solves run concurrently, ipopt_solver.cpp; MUMPS ones take turns). The progress callback is
// never called from two threads at once, and once it (or options.stop_requested) asks to stop,
// the run is cancelled and every start stops. Without a time limit the answer is the sequential
// one: each start's result depends on nothing but its own plan (test_concurrency.cpp, also under
// ThreadSanitizer).
std::vector<SolveResult> improve_side_by_side(const Scenario& scenario, const PlannerOptions& options,
                                              const SearchRunner& improve, const std::vector<Plan>& starts,
                                              const RunContext& run);

SolveResult stopped_before_a_plan(const RunContext& run, const std::string& reason) {
  SolveResult r = no_plan_result(reason);
  r.status = run.cancelled() ? SolveStatus::kCancelled : SolveStatus::kTimeLimit;
  r.message = (run.cancelled() ? "cancelled" : "time limit reached") + std::string(" before a starting plan existed (") +
              reason + ")";
  return r;
}

std::vector<SolveResult> improve_side_by_side(const Scenario& scenario, const PlannerOptions& options,
                                              const SearchRunner& improve, const std::vector<Plan>& starts,
                                              const RunContext& run) {
  std::mutex progress_mutex;
  RunContext serial = run;
  if (const ProgressCallback& progress = run.progress()) {
    serial = run.with_progress([&progress_mutex, &progress](const IterateRecord& record) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      return progress(record);
    });
  }

  std::vector<SolveResult> results(starts.size());
  std::vector<std::exception_ptr> errors(starts.size());
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < starts.size(); i = next++) {
      try {
        results[i] = improve_plan(scenario, options, improve, starts[i], serial);
      } catch (...) {
        errors[i] = std::current_exception();
        run.cancel();  // the error ends the run: the other starts need not finish
      }
    }
  };
  const size_t threads = std::min<size_t>(starts.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

// Under a battery budget (max_energy_j): no stage can bring a start's energy down to the budget
// (the trajectory step's energy rows hold a start above it infeasible), so starts above it are left
// out, and the least-energy start (starts/least_energy.h) is added when the first start was one of
// them. Its place in the list is the first start's. No budget: the starts are returned as they are.
std::vector<Plan> within_energy_budget(const Scenario& scenario, std::vector<Plan> starts, std::string& why_none) {
  if (!scenario.max_energy_j) return starts;
  const int energy = family_index("energy");
  auto within = [&](const Plan& plan) { return evaluate(scenario, plan).violations[energy] <= 0.0; };
  const bool first_over = !starts.empty() && !within(starts.front());
  std::vector<Plan> kept;
  if (first_over) {
    // Only where the position families hold: mobility, endpoints, zones, area, accel, energy.
    if (std::optional<Plan> least = least_energy_plan(scenario)) {
      const Evaluation e = evaluate(scenario, *least);
      bool clear = true;
      for (const char* family : {"mobility", "start", "end", "no_fly", "flight_area", "accel", "energy"})
        clear = clear && e.violations.at(family) <= 0.0;
      if (clear) kept.push_back(std::move(*least));
    }
  }
  for (Plan& plan : starts)
    if (within(plan)) kept.push_back(std::move(plan));
  if (kept.empty() && !starts.empty())
    why_none = "max_energy_j: no starting plan flies within the usable " + format_number(scenario.usable_energy_j()) +
               " J (the least-energy start breaks a limit or the budget; no plan uses less than " +
               format_number(least_mission_energy(scenario).energy_j) + " J)";
  return kept;
}

}  // namespace

SolveResult improve_plan(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                         const Plan& initial, const RunContext& run) {
  PlanSearch search(scenario, options, run);
  // A fixed wing's start keeps moving where it would hover (starts/keep_moving.h).
  search.start(initial.slots() == scenario.slots() ? keep_moving(scenario, initial) : initial);  // start() validates the plan
  return improve(search, options);
}

SolveResult plan_from_starts(const Scenario& scenario, const PlannerOptions& options, SearchRunner improve,
                             const RunContext& run) {
  // With free endpoints AO depends strongly on where it starts: try several, keep the best.
  const int wanted = options.starts > 0 ? options.starts : (!scenario.start && !scenario.end ? 2 : 1);
  std::string no_start;
  const StopCondition stop = [&run] { return run.should_stop(); };
  const std::vector<Plan> starts = within_energy_budget(
      scenario,
      scenario.has_airspace_limits()
          ? obstacle_free_start_plans(scenario, options.initial_path, wanted, no_start, nullptr, stop)
          : multi_start_plans(scenario, wanted),
      no_start);
  if (starts.empty()) return run.should_stop() ? stopped_before_a_plan(run, no_start) : no_plan_result(no_start);
  if (starts.size() == 1) return improve_plan(scenario, options, improve, starts.front(), run);
  const std::vector<SolveResult> results = improve_side_by_side(scenario, options, improve, starts, run);
  SolveResult best;
  size_t best_index = 0;
  for (size_t i = 0; i < results.size(); ++i) {
    const SolveResult& r = results[i];
    const bool better = r.success() && (!best.success() || r.evaluation.guaranteed_secrecy_rate_bits_per_hz >
                                                               best.evaluation.guaranteed_secrecy_rate_bits_per_hz);
    if (i == 0 || better) {
      best = r;
      best_index = i;
    }
  }
  const size_t tried = results.size();
  best.message += "; best of " + std::to_string(tried) + " starts (start " + std::to_string(best_index + 1) + ")";
  return best;
}

}  // namespace uav_relay_planner
