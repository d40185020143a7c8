// Data ferrying (the paper's reference [WZMA], Sec. V-B benchmark) as a mode: the timeline from
// starts/baseline_plans.h, then the DC power stage with the ferry's slot mask.
#include <cstdio>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "power_stage.h"

namespace uav_relay_planner {

namespace {

Vec2 ground_xy(const Vec3& p) { return Vec2(p.x(), p.y()); }

}  // namespace

SolveResult plan_ferry(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress) {
  return plan_ferry(scenario, options, RunContext(options, progress));
}

SolveResult plan_ferry(const Scenario& scenario, const PlannerOptions& options, const RunContext& run) {
  // Data ferrying ignores the scenario's start and end points, as in the paper: it always starts
  // above Alice and ends above Bob, and is planned and evaluated on a copy with free endpoints.
  const Scenario free_scenario = free_endpoints(scenario);
  validate(free_scenario);
  validate(options);
  const FerryTimeline t = best_ferry_timeline(free_scenario);
  const Plan initial = ferry_initial_plan(free_scenario, t);
  if (free_scenario.has_airspace_limits()) {
    // The baseline's route is fixed (hover over Alice, straight to Bob): no-fly zones on it or a
    // flight area that excludes it make the baseline undefined, which is said, not hidden.
    const Evaluation ev = evaluate(free_scenario, initial);
    const double no_fly = ev.violations.at("no_fly"), outside = ev.violations.at("flight_area");
    if (no_fly > 0.0 || outside > 0.0) {
      SolveResult r;
      r.status = SolveStatus::kInfeasible;
      r.message = "data ferrying: the fixed route (hover above Alice, straight to Bob, hover above Bob) " +
                  std::string(no_fly > 0.0 ? "enters a no-fly zone" : "leaves flight_area") + " (by " +
                  format_number(no_fly > 0.0 ? ev.no_fly_violation_m : outside * free_scenario.step_m()) +
                  " m); the ferry baseline needs that route clear";
      return r;
    }
  }
  char what[320];
  if (!t.fits()) {
    // Not an error: the best ferrying plan is to send nothing (rate 0, feasible).
    const Scenario& s = free_scenario;
    const double distance = (ground_xy(s.bob) - ground_xy(s.alice)).norm();
    std::snprintf(what, sizeof what,
                  "horizon too short for data ferrying: trip needs %g s (%g m at %g m/s) plus a slot "
                  "hovering above Alice and one above Bob (%d slots of %g s), horizon is %g s (%d slots); "
                  "zero-power plan",
                  distance / s.max_speed_mps, distance, s.max_speed_mps, t.transit_slots + 2, s.slot_s, s.horizon_s,
                  s.slots());
    PlanSearch search(free_scenario, options, run);
    search.start(initial);
    return search.finish(SolveStatus::kConverged, what);
  }
  std::snprintf(what, sizeof what,
                "data ferrying: receive %d slots above Alice, fly %d slots, transmit %d slots above Bob, "
                "closed-form rate %.6g bits/s/Hz",
                t.receive_slots, t.transit_slots, t.transmit_slots, ferry_secrecy_rate(free_scenario, t));
  return detail::run_power_stage(free_scenario, options, run, initial, ferry_power_mask(t), what);
}

}  // namespace uav_relay_planner
