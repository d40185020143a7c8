// Issue 14 item 2: solver.time_limit_s and a cancel are honoured while OMPL plans the initial
// path, and solve_time_s counts the whole run. The adversarial run: config/paper_obstacles.yaml
// with initial_path.max_iterations 1e7 and time_budget_s 60 took 60.8 s with time_limit_s 2,
// reported "converged" and solve_time_s 0.38 s.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>

#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// RRT* keeps improving its path until its own budget (60 s) or the iteration cap (1e7) ends it.
void load_slow_ompl(urp::Scenario& s, urp::PlannerOptions& o) {
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper_obstacles.yaml", s, o,
                          {"initial_path.max_iterations=10000000", "initial_path.time_budget_s=60"});
}

}  // namespace

TEST(TimeLimit, CoversOmplPathPlanningAndSolveTimeCountsIt) {
  urp::Scenario s;
  urp::PlannerOptions o;
  load_slow_ompl(s, o);
  o.time_limit_s = 0.5;
  const auto began = Clock::now();
  const urp::SolveResult r = urp::plan_relay(s, o, urp::PlanMode::kAlternating);
  const double wall_s = seconds_since(began);
  // Generous: the limit is 0.5 s, the old code took the full 60 s OMPL budget.
  EXPECT_LT(wall_s, 10.0) << "the time limit did not stop OMPL: " << r.message;
  // Stopped with OMPL's path as the plan; with equal power it is not yet feasible, so the status
  // is kInfeasible and the message says why the run stopped.
  EXPECT_TRUE(r.status == urp::SolveStatus::kTimeLimit || r.status == urp::SolveStatus::kInfeasible)
      << urp::to_string(r.status) << ": " << r.message;
  EXPECT_EQ(r.message.rfind("time limit reached", 0), 0u) << r.message;
  EXPECT_GE(r.solve_time_s, 0.5) << "solve_time_s must count the path planning";
  EXPECT_LE(r.solve_time_s, wall_s + 1e-6);
  if (r.success()) EXPECT_TRUE(r.evaluation.feasible);
}

TEST(TimeLimit, ACancelStopsOmplToo) {
  urp::Scenario s;
  urp::PlannerOptions o;
  load_slow_ompl(s, o);
  const auto began = Clock::now();
  std::atomic<int> polls{0};
  o.stop_requested = [&] {
    ++polls;
    return seconds_since(began) > 0.3;
  };
  const urp::SolveResult r = urp::plan_relay(s, o, urp::PlanMode::kAlternating);
  EXPECT_LT(seconds_since(began), 10.0) << "the cancel did not stop OMPL: " << r.message;
  EXPECT_TRUE(r.status == urp::SolveStatus::kCancelled || r.status == urp::SolveStatus::kInfeasible)
      << urp::to_string(r.status) << ": " << r.message;
  EXPECT_EQ(r.message.rfind("cancelled", 0), 0u) << r.message;
  EXPECT_GT(polls.load(), 0);
}
