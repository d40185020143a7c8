// The paper's benchmarks (Sec. V-B, Fig. 3): static relaying and data ferrying. Each test is a
// scenario, a claim from the paper (or from the model), and an assertion that says what was seen.
// Scenarios are the paper's with free endpoints, on 1 s or 2 s slots to keep each test short.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"
#include "../support/scenarios.h"

namespace urp = uav_relay_planner;

namespace {

using uav_relay_planner_test::describe;
using uav_relay_planner_test::paper_free;

double distance(const urp::Vec2& q, const urp::Vec3& p) { return (q - urp::Vec2(p.x(), p.y())).norm(); }

}  // namespace

// The static relay sits between Alice and Bob, nearer Bob (Eve hears only the relay, so the relay
// keeps its own link to Bob strong and lets Alice's link set the rate), and off the Alice-Bob axis
// on the side away from Eve: at y = 0 the links to Alice and Bob are stationary in y while Eve's
// gain falls at first order as the UAV moves to y < 0.
TEST(BaselineStatic, PointLiesBetweenAliceAndBobAwayFromEve) {
  const urp::Scenario s = paper_free(100.0, 2.0);
  const urp::StaticPoint sp = urp::find_static_point(s);
  const double d = s.bob.x() - s.alice.x();
  const std::string where = "static point (" + std::to_string(sp.point.x()) + ", " + std::to_string(sp.point.y()) +
                            ") m, closed-form rate " + std::to_string(sp.avg_secrecy_rate_bps_hz);
  EXPECT_GT(sp.point.x(), 0.5 * d) << where;
  EXPECT_LT(sp.point.x(), d) << where;
  EXPECT_LT(sp.point.y(), 0.0) << where << ": not on the far side of the axis from Eve at y = 100 m";
  EXPECT_LT(distance(sp.point, s.bob), distance(sp.point, s.eves[0]))
      << where << ": Eve hears the relay better than Bob";
  EXPECT_GT(sp.avg_secrecy_rate_bps_hz, 0.0) << where;
}

// The searched point is a maximum of the static rate: no point of a 5 m lattice around it, and no
// point of an independent 20 m grid over the whole region, does better.
TEST(BaselineStatic, SearchedPointIsTheMaximumOfTheStaticRate) {
  const urp::Scenario s = paper_free(100.0, 2.0);
  const urp::StaticPoint sp = urp::find_static_point(s);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const urp::Vec2 q = sp.point + urp::Vec2(5.0 * i, 5.0 * j);
      EXPECT_LE(urp::static_secrecy_rate(s, q), sp.avg_secrecy_rate_bps_hz + 1e-12)
          << "at (" << q.x() << ", " << q.y() << ")";
    }
  double grid_best = 0.0;
  for (double x = -500.0; x <= 2500.0; x += 20.0)
    for (double y = -800.0; y <= 800.0; y += 20.0) grid_best = std::max(grid_best, urp::static_secrecy_rate(s, {x, y}));
  EXPECT_GE(sp.avg_secrecy_rate_bps_hz, grid_best) << "a 20 m grid found " << grid_best;
  EXPECT_LT(sp.evaluations, 100000);
}

// The static plan is an ordinary plan: it hovers at the reported point, passes the evaluator on
// the free-endpoint scenario, and its DC power allocation reaches the closed-form optimum.
TEST(BaselineStatic, PlanPassesTheEvaluatorAndReachesTheClosedForm) {
  const urp::Scenario s = paper_free(100.0, 2.0);
  const urp::SolveResult r = urp::plan_static(s, urp::PlannerOptions{});
  ASSERT_TRUE(r.success()) << describe(r);
  const urp::Evaluation ev = urp::evaluate(s, r.plan);
  EXPECT_TRUE(ev.feasible) << describe(r);
  EXPECT_DOUBLE_EQ(ev.secrecy_rate_bits_per_hz, r.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_EQ(r.message.rfind("static point (", 0), 0u) << r.message;
  const urp::StaticPoint sp = urp::find_static_point(s);
  for (int n = 0; n < r.plan.slots(); ++n) ASSERT_EQ(r.plan.position(n), sp.point) << "slot " << n;
  EXPECT_NEAR(ev.avg_secrecy_rate_bps_hz, sp.avg_secrecy_rate_bps_hz, 1e-3 * sp.avg_secrecy_rate_bps_hz) << describe(r);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.front().stage, "initial");
}

// Fixed endpoints are ignored (as in the paper): the static relay of the paper's fixed-endpoint
// scenario is the free-endpoint one, evaluated with free endpoints.
TEST(BaselineStatic, IgnoresFixedEndpoints) {
  urp::Scenario fixed = paper_free(60.0, 2.0);
  fixed.start = urp::Vec2(200.0, -100.0);
  fixed.end = urp::Vec2(1800.0, -100.0);
  const urp::SolveResult r = urp::plan_static(fixed, urp::PlannerOptions{});
  ASSERT_TRUE(r.success()) << describe(r);
  const urp::Evaluation ev = urp::evaluate(urp::free_endpoints(fixed), r.plan);
  EXPECT_TRUE(ev.feasible);
  EXPECT_DOUBLE_EQ(ev.secrecy_rate_bits_per_hz, r.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_EQ(r.plan.position(0), urp::find_static_point(paper_free(60.0, 2.0)).point);
}

// A horizon shorter than the trip (2000 m at 50 m/s = 40 s) leaves nothing to ferry: rate 0, a
// feasible plan, status converged and a message saying why; not an error.
TEST(BaselineFerry, HorizonShorterThanTheTripGivesZeroRate) {
  const urp::Scenario s = paper_free(30.0, 1.0);
  const urp::SolveResult r = urp::plan_ferry(s, urp::PlannerOptions{});
  EXPECT_TRUE(r.success()) << describe(r);
  EXPECT_EQ(r.status, urp::SolveStatus::kConverged) << describe(r);
  EXPECT_EQ(r.evaluation.secrecy_rate_bits_per_hz, 0.0) << describe(r);
  EXPECT_EQ(r.message.rfind("horizon too short for data ferrying: trip needs 40 s", 0), 0u) << r.message;
  for (int n = 0; n < r.plan.slots(); ++n) {
    EXPECT_EQ(r.plan.source_power_w[n], 0.0);
    EXPECT_EQ(r.plan.relay_power_w[n], 0.0);
  }
  EXPECT_TRUE(urp::evaluate(s, r.plan).feasible);
  // 40 s of flight on 1 s slots is 40 moves: 39 slots in transit plus one hover slot at each end.
  EXPECT_FALSE(urp::best_ferry_timeline(paper_free(40.0, 1.0)).fits());
  EXPECT_TRUE(urp::best_ferry_timeline(paper_free(41.0, 1.0)).fits());
}

// The ferry plan follows its timeline: above Alice while the source sends, straight to Bob within
// Vmax with both transmitters silent, above Bob while the relay sends; it passes the evaluator and
// its DC powers reach the closed-form optimum of the chosen split.
TEST(BaselineFerry, PlanFollowsTheTimelineAndPassesTheEvaluator) {
  const urp::Scenario s = paper_free(100.0, 2.0);
  const urp::SolveResult r = urp::plan_ferry(s, urp::PlannerOptions{});
  ASSERT_TRUE(r.success()) << describe(r);
  const urp::Evaluation ev = urp::evaluate(s, r.plan);
  EXPECT_TRUE(ev.feasible) << describe(r);
  const urp::FerryTimeline t = urp::best_ferry_timeline(s);
  ASSERT_TRUE(t.fits());
  EXPECT_EQ(t.trip_moves, 20);  // 2000 m at 100 m per slot
  EXPECT_EQ(t.receive_slots + t.transit_slots + t.transmit_slots, s.slots());
  const urp::Vec2 alice(s.alice.x(), s.alice.y()), bob(s.bob.x(), s.bob.y());
  for (int n = 0; n < s.slots(); ++n) {
    if (n < t.receive_slots) {
      EXPECT_EQ(r.plan.position(n), alice) << "slot " << n;
      EXPECT_EQ(r.plan.relay_power_w[n], 0.0) << "slot " << n;
    } else if (n < t.first_transmit_slot()) {
      EXPECT_EQ(r.plan.source_power_w[n], 0.0) << "transit slot " << n;
      EXPECT_EQ(r.plan.relay_power_w[n], 0.0) << "transit slot " << n;
    } else {
      EXPECT_EQ(r.plan.position(n), bob) << "slot " << n;
      EXPECT_EQ(r.plan.source_power_w[n], 0.0) << "slot " << n;
    }
  }
  const double closed_form = urp::ferry_secrecy_rate(s, t);
  EXPECT_NEAR(ev.avg_secrecy_rate_bps_hz, closed_form, 1e-3 * closed_form) << describe(r);
  for (int n1 = 1; n1 <= urp::ferry_max_receive_slots(s); ++n1)
    EXPECT_LE(urp::ferry_secrecy_rate(s, urp::ferry_timeline(s, n1)), closed_form) << "split n1 = " << n1;
}

// Paper, second observation of Fig. 3: for small T the static relay beats data ferrying, because
// the trip takes most of the horizon. T = 42 s on 1 s slots leaves 3 hover slots after the 40 s
// trip. (The ferry overtakes the static relay at T = 44 s on this grid.)
TEST(BaselinePaper, StaticBeatsFerryWhenTheTripBarelyFits) {
  const urp::Scenario s = paper_free(42.0, 1.0);
  const urp::SolveResult st = urp::plan_static(s, urp::PlannerOptions{});
  const urp::SolveResult fe = urp::plan_ferry(s, urp::PlannerOptions{});
  ASSERT_TRUE(st.success()) << describe(st);
  ASSERT_TRUE(fe.success()) << describe(fe);
  EXPECT_GT(fe.evaluation.avg_secrecy_rate_bps_hz, 0.0) << describe(fe);
  EXPECT_GT(st.evaluation.avg_secrecy_rate_bps_hz, fe.evaluation.avg_secrecy_rate_bps_hz)
      << "static: " << describe(st) << "\nferry: " << describe(fe);
}

// On a long horizon the trip is a small part of the mission and hovering right above each node
// pays: data ferrying beats the static relay by a wide margin.
TEST(BaselinePaper, FerryBeatsStaticOnALongHorizon) {
  const urp::Scenario s = paper_free(200.0, 2.0);
  const urp::SolveResult st = urp::plan_static(s, urp::PlannerOptions{});
  const urp::SolveResult fe = urp::plan_ferry(s, urp::PlannerOptions{});
  ASSERT_TRUE(st.success()) << describe(st);
  ASSERT_TRUE(fe.success()) << describe(fe);
  EXPECT_GT(fe.evaluation.avg_secrecy_rate_bps_hz, 2.0 * st.evaluation.avg_secrecy_rate_bps_hz)
      << "static: " << describe(st) << "\nferry: " << describe(fe);
}

// With Eve at Bob's position she hears the relay at least as well as Bob everywhere: no secrecy is
// possible, and both baselines return the feasible zero-rate answer rather than failing.
TEST(BaselineDegenerate, EveAtBobGivesZeroRateForBoth) {
  urp::Scenario s = paper_free(100.0, 2.0);
  s.eves = {s.bob};
  const urp::SolveResult st = urp::plan_static(s, urp::PlannerOptions{});
  const urp::SolveResult fe = urp::plan_ferry(s, urp::PlannerOptions{});
  EXPECT_TRUE(st.success()) << describe(st);
  EXPECT_TRUE(fe.success()) << describe(fe);
  EXPECT_NEAR(st.evaluation.avg_secrecy_rate_bps_hz, 0.0, 1e-9) << describe(st);
  EXPECT_NEAR(fe.evaluation.avg_secrecy_rate_bps_hz, 0.0, 1e-9) << describe(fe);
  EXPECT_EQ(urp::find_static_point(s).avg_secrecy_rate_bps_hz, 0.0);
}
