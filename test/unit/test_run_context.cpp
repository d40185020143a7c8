// One planning run, one context (search/run_context.h): every strategy of a run shares its clock,
// its cancellation and its progress callback; the endpoint rule is asked of the mode table; a
// solver's NaN is a plan the evaluator judges, while a user's NaN is bad input at the edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/scenarios.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/families/subproblem.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace uav_relay_planner {
namespace {

using uav_relay_planner_test::paper_free;

IterateRecord row_named(const std::string& member) {
  IterateRecord row;
  row.member = member;
  return row;
}

// A strategy that cancels (its progress callback said stop) stops every other holder of the run.
TEST(RunContext, CopiesShareTheCancellationAndRenameOnlyTheirRows) {
  std::vector<std::string> seen;
  const RunContext run(PlannerOptions{}, [&seen](const IterateRecord& r) {
    seen.push_back(r.member);
    return r.member != "coarse mesh: ao";  // stop at this row
  });
  const RunContext member = run.as_member("coarse mesh");
  EXPECT_TRUE(member.report(row_named("")));
  EXPECT_FALSE(run.cancelled()) << "a row the callback accepted cancelled the run";
  EXPECT_FALSE(member.report(row_named("ao")));
  EXPECT_TRUE(run.cancelled()) << "the member's cancel did not reach the run it is a part of";
  EXPECT_TRUE(run.as_member("other").should_stop()) << "a later member of a cancelled run would still run";
  EXPECT_EQ(seen, (std::vector<std::string>{"coarse mesh", "coarse mesh: ao"}));
}

TEST(RunContext, TheTimeLimitCountsFromTheRunsStart) {
  PlannerOptions options;
  options.time_limit_s = 1e-9;
  const RunContext run(options);
  while (run.elapsed_s() < 1e-9) {
  }
  EXPECT_TRUE(run.expired());
  EXPECT_FALSE(run.cancelled()) << "a time-out is not a cancel";
  EXPECT_FALSE(RunContext(PlannerOptions{}).expired()) << "time_limit_s = 0 means no limit";
}

// The search stops when its run stops, whoever stopped it: before, each PlanSearch had a clock
// and a cancel flag of its own.
TEST(RunContext, APlanSearchStopsWhenItsRunIsCancelledElsewhere) {
  const Scenario s = paper_free(20.0, 1.0);
  const PlannerOptions options;
  const RunContext run(options);
  Plan silent = initial_plan(s);  // the straight line with the relay and source silent: feasible
  std::fill(silent.source_power_w.begin(), silent.source_power_w.end(), 0.0);
  std::fill(silent.relay_power_w.begin(), silent.relay_power_w.end(), 0.0);
  PlanSearch search(s, options, run);
  search.start(silent);
  ASSERT_TRUE(search.current_feasible());
  run.cancel();
  EXPECT_EQ(search.step(Subproblem::kPower, 1, 1), StepOutcome::kStopped);
  EXPECT_EQ(search.finish(StepOutcome::kStopped, false).status, SolveStatus::kCancelled);
}

// Mode best's members all run on the one clock: every history row counts from the run's start.
TEST(RunContext, BestsHistoryRowsCountFromTheRunsStart) {
  const Scenario s = paper_free(30.0, 1.0);
  const SolveResult r = plan_relay(s, PlannerOptions{}, PlanMode::kBest);
  ASSERT_TRUE(r.success()) << r.message;
  ASSERT_FALSE(r.history.empty());
  for (size_t k = 1; k < r.history.size(); ++k)
    EXPECT_GE(r.history[k].elapsed_s, r.history[k - 1].elapsed_s) << "row " << k << " (" << r.history[k].member << ")";
  EXPECT_LE(r.history.back().elapsed_s, r.solve_time_s) << "a row later than the run's end";
}

// A cancelled best run says so (the portfolio reports statuses as they are).
TEST(RunContext, ACancelledBestRunIsReportedCancelled) {
  const Scenario s = paper_free(30.0, 1.0);
  int rows = 0;
  const SolveResult r = plan_relay(s, PlannerOptions{}, PlanMode::kBest, [&rows](const IterateRecord&) { return ++rows < 3; });
  EXPECT_EQ(r.status, SolveStatus::kCancelled) << to_string(r.status) << ": " << r.message;
  EXPECT_TRUE(r.evaluation.feasible) << "a cancelled run still returns its best feasible plan";
}

// A portfolio cut by its time limit says so. Before, members skipped because the time had run out
// left no trace: config/paper.yaml with time_limit_s 1 reported "converged" after 1.002 s
// without the joint NLP and the exact improvements. Claim: a best run reports converged only
// when every member ran (on paper.yaml, N = 200 with fixed endpoints: the joint NLP and the
// masked power re-solve are in its message); else time_limit, naming what did not run.
TEST(RunContext, ABestRunCutByItsTimeLimitIsNeverReportedConverged) {
  PlannerOptions options;
  const Scenario s = uav_relay_planner_test::config_scenario("paper.yaml");
  for (double limit_s : {0.3, 1.0}) {
    options.time_limit_s = limit_s;
    const SolveResult r = plan_relay(s, options, PlanMode::kBest);
    const bool every_member_ran =
        r.message.find(" joint ") != std::string::npos && r.message.find("power re-solve") != std::string::npos;
    if (r.status == SolveStatus::kConverged)
      EXPECT_TRUE(every_member_ran) << "limit " << limit_s << " s: converged although cut: " << r.message;
    else
      EXPECT_EQ(r.status, SolveStatus::kTimeLimit) << "limit " << limit_s << " s: " << r.message;
    if (!every_member_ran)
      EXPECT_NE(r.message.find("not run"), std::string::npos) << "limit " << limit_s << " s: " << r.message;
  }
}

TEST(Subproblems, OneEnumInAlgorithmOnesOrderNamesEveryStage) {
  EXPECT_EQ(subproblem_index(Subproblem::kPower), 0);
  EXPECT_EQ(subproblem_index(Subproblem::kTrajectory), 1);
  EXPECT_EQ(subproblem_index(Subproblem::kJoint), kSubproblemCount - 1);
  EXPECT_STREQ(to_string(Subproblem::kPower), "power");
  EXPECT_STREQ(to_string(Subproblem::kTrajectory), "trajectory");
  EXPECT_STREQ(to_string(Subproblem::kJoint), "joint");
}

// Which modes cannot plan from where a UAV is comes from the table (ignores_endpoints) alone.
TEST(EndpointRule, ReplanRefusesExactlyTheModesTheTableSaysIgnoreTheStart) {
  const Scenario mission = paper_free(20.0, 1.0);
  const Plan old = initial_plan(mission);
  PlannerOptions quick;
  quick.max_outer_iterations = 1;
  for (const ModeInfo& m : mode_table()) {
    std::string error;
    try {
      require_plans_from_start(m.mode, "mode", "resume a mission");
    } catch (const InputError& e) {
      error = e.what();
    }
    EXPECT_EQ(!error.empty(), m.ignores_endpoints) << m.name << ": " << error;
    if (!m.ignores_endpoints) continue;
    EXPECT_EQ(error.rfind(std::string("mode: ") + m.name + " ignores the start", 0), 0u) << error;
    for (const ModeInfo& usable : mode_table())
      if (!usable.ignores_endpoints)
        EXPECT_NE(error.find(usable.name), std::string::npos) << error << " does not offer " << usable.name;
    EXPECT_THROW(replan(mission, old, 5, quick, m.mode), InputError) << m.name;
  }
}

// At the edges a NaN is bad input naming the field; inside, a solver's NaN is an infeasible plan.
TEST(NonFinitePlans, AWarmStartWithANanIsAnInputErrorNamingTheField) {
  const Scenario s = paper_free(20.0, 1.0);
  Plan warm = initial_plan(s);
  warm.y_m[4] = std::nan("");
  std::string error;
  try {
    plan_relay_from(s, PlannerOptions{}, PlanMode::kAlternating, warm);
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("plan.y_m[4]: must be finite"), std::string::npos) << "got: " << error;
  EXPECT_THROW(replan(s, warm, 2, PlannerOptions{}, PlanMode::kAlternating), InputError);
}

}  // namespace
}  // namespace uav_relay_planner
