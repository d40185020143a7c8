// Issue 14 item 11: LDL^T solves run concurrently (ipopt_solver.cpp takes its lock only for MUMPS)
// and multi-start runs its starts side by side. Concurrent answers must equal the sequential ones
// bit for bit. scripts/tsan runs this file under ThreadSanitizer.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;

namespace {

struct Case {
  urp::Scenario scenario;
  urp::PlannerOptions options;
};

Case load(const std::string& config, const std::vector<std::string>& overrides) {
  Case c;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + config, c.scenario, c.options, overrides);
  return c;
}

// Same plan, same iterations: nothing leaked between the two solves.
void expect_same(const urp::SolveResult& a, const urp::SolveResult& b, const std::string& what) {
  EXPECT_EQ(a.plan.x_m, b.plan.x_m) << what;
  EXPECT_EQ(a.plan.y_m, b.plan.y_m) << what;
  EXPECT_EQ(a.plan.source_power_w, b.plan.source_power_w) << what;
  EXPECT_EQ(a.plan.relay_power_w, b.plan.relay_power_w) << what;
  EXPECT_EQ(a.ipopt_iterations, b.ipopt_iterations) << what;
  EXPECT_EQ(a.status, b.status) << what;
}

}  // namespace

TEST(Concurrency, TwoSolvesAtOnceGiveTheSequentialAnswers) {
  // A fixed-endpoint AO solve and one around no-fly zones (OMPL first), N = 50 each.
  const Case cases[] = {load("paper.yaml", {"slot_s=2"}), load("paper_obstacles.yaml", {"slot_s=2"})};
  std::vector<urp::SolveResult> sequential;
  for (const Case& c : cases) sequential.push_back(urp::plan_relay(c.scenario, c.options, urp::PlanMode::kAlternating));
  ASSERT_TRUE(sequential[0].success()) << sequential[0].message;

  std::vector<urp::SolveResult> together(4);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)  // each case twice, all four at once
    threads.emplace_back([&, k] { together[k] = urp::plan_relay(cases[k % 2].scenario, cases[k % 2].options, urp::PlanMode::kAlternating); });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 4; ++k) expect_same(together[k], sequential[k % 2], "concurrent solve " + std::to_string(k));
}

// plan_relay() runs the two starts of a free-endpoint scenario side by side; the answer is the
// best of the two solved one after the other.
TEST(Concurrency, SideBySideStartsGiveTheSequentialBest) {
  const Case c = load("paper_free.yaml", {"slot_s=2", "solver.starts=2"});
  const std::vector<urp::Plan> starts = urp::multi_start_plans(c.scenario, 2);
  ASSERT_EQ(starts.size(), 2u);
  urp::SolveResult best;
  for (size_t i = 0; i < starts.size(); ++i) {
    urp::SolveResult r = urp::plan_relay_from(c.scenario, c.options, urp::PlanMode::kAlternating, starts[i]);
    if (i == 0 || (r.success() && r.evaluation.secrecy_rate_bits_per_hz > best.evaluation.secrecy_rate_bits_per_hz))
      best = r;
  }
  int calls = 0;
  const urp::SolveResult side_by_side =
      urp::plan_relay(c.scenario, c.options, urp::PlanMode::kAlternating, [&](const urp::IterateRecord&) {
        ++calls;  // never called from two threads at once (a data race here would show under TSan)
        return true;
      });
  expect_same(side_by_side, best, "side-by-side starts");
  EXPECT_GT(calls, 2);
}
