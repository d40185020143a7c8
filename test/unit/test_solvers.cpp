// The paper's claims, asserted on our numbers: SCP and DC are monotone and feasible, AO beats
// SCP alone, the optimised trajectory bends toward Alice and Bob and away from Eve (Fig. 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/search/repair.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/planner.h"

namespace uav_relay_planner {
namespace {

// Sec. V: Alice (0,0,0), Bob (2000,0,0), Eve (1000,100,0), H = 100 m, 50 m/s, 10 dBm, 80 dB,
// start (200,-100), end (1800,-100), T = 100 s. The slot length sets N.
Scenario paper(double slot_s) {
  Scenario s;
  s.slot_s = slot_s;
  return s;
}

// Every iterate after the initial plan is feasible, and the true rate never falls.
void expect_monotone_and_feasible(const SolveResult& r) {
  ASSERT_GE(r.history.size(), 2u) << "no iterate recorded";
  for (size_t i = 1; i < r.history.size(); ++i) {
    const IterateRecord& it = r.history[i];
    EXPECT_TRUE(it.feasible) << "iterate " << i << " (" << it.stage << ") violates by " << it.max_violation;
    if (i >= 2) {
      EXPECT_GE(it.secrecy_rate_bits_per_hz, r.history[i - 1].secrecy_rate_bits_per_hz - 1e-9)
          << "rate fell at iterate " << i << " (" << it.stage << ")";
    }
  }
  EXPECT_TRUE(r.success()) << to_string(r.status) << ": " << r.message;
  EXPECT_TRUE(r.evaluation.feasible) << r.evaluation.violations.worst() << " = " << r.evaluation.max_violation;
}

double min_distance_m(const Plan& p, const Vec3& node) {
  double best = 1e300;
  for (int n = 0; n < p.slots(); ++n) best = std::min(best, (p.position(n) - Vec2(node.x(), node.y())).norm());
  return best;
}

TEST(TrajectoryScp, EveryIterateIsFeasibleAndTheRateNeverFalls) {
  const SolveResult r = plan_relay(paper(2.0), PlannerOptions{}, PlanMode::kTrajectory);
  expect_monotone_and_feasible(r);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.message;
}

TEST(PowerDc, EveryIterateIsFeasibleAndTheRateNeverFalls) {
  const SolveResult r = plan_relay(paper(2.0), PlannerOptions{}, PlanMode::kPower);
  expect_monotone_and_feasible(r);
  // DC keeps the trajectory: the straight line.
  const Plan line = straight_line_trajectory(paper(2.0));
  for (int n = 0; n < line.slots(); ++n) ASSERT_EQ(r.plan.position(n), line.position(n)) << "slot " << n;
}

TEST(PaperScenario, AlternatingBeatsTrajectoryOnlyWhichBeatsTheStraightLine) {
  const Scenario s = paper(0.5);  // the paper's own N = 200
  const SolveResult scp = plan_relay(s, PlannerOptions{}, PlanMode::kTrajectory);
  const SolveResult ao = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating);
  expect_monotone_and_feasible(scp);
  expect_monotone_and_feasible(ao);
  // The straight line with equal power breaks Eve's causality; made feasible it is our baseline.
  Plan line = initial_plan(s);
  scale_relay_power_to_feasible(s, line);
  const double line_rate = evaluate(s, line).avg_secrecy_rate_bps_hz;
  EXPECT_GT(scp.evaluation.avg_secrecy_rate_bps_hz, line_rate + 0.5)
      << "trajectory optimisation should raise the rate a lot even at constant power (Fig. 2)";
  EXPECT_GT(ao.evaluation.avg_secrecy_rate_bps_hz, scp.evaluation.avg_secrecy_rate_bps_hz)
      << "optimising the power too should add to the trajectory-only rate";
}

TEST(PaperScenario, OptimisedTrajectoryBendsTowardAliceAndBobAndAwayFromEve) {
  const Scenario s = paper(1.0);
  const SolveResult r = plan_relay(s, PlannerOptions{}, PlanMode::kTrajectory);
  ASSERT_TRUE(r.success()) << r.message;
  const Plan line = straight_line_trajectory(s);
  EXPECT_LT(min_distance_m(r.plan, s.alice), min_distance_m(line, s.alice) - 50.0) << "does not approach Alice";
  EXPECT_LT(min_distance_m(r.plan, s.bob), min_distance_m(line, s.bob) - 50.0) << "does not approach Bob";
  // Where the UAV passes Eve's x, it is farther south than the straight line (Eve is north).
  for (int n = 0; n < r.plan.slots(); ++n) {
    if (std::abs(r.plan.x_m[n] - s.eves[0].x()) < 50.0) {
      EXPECT_LT(r.plan.y_m[n], -100.0) << "slot " << n << " passes Eve at y = " << r.plan.y_m[n];
    }
  }
}

TEST(FreeEndpoints, WarmStartFromTheFixedEndpointPlanNeverEndsLower) {
  const Scenario fixed = paper(2.0);
  Scenario free_ends = fixed;
  free_ends.start.reset();
  free_ends.end.reset();
  const SolveResult base = plan_relay(fixed, PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(base.success()) << base.message;
  const SolveResult warm = plan_relay_from(free_ends, PlannerOptions{}, PlanMode::kAlternating, base.plan);
  ASSERT_TRUE(warm.success()) << warm.message;
  EXPECT_GE(warm.evaluation.secrecy_rate_bits_per_hz, base.evaluation.secrecy_rate_bits_per_hz - 1e-9);
}

TEST(Eavesdroppers, ASecondEveOnTheFirstGivesTheSameOptimum) {
  const Scenario one = paper(4.0);
  Scenario twice = one;
  twice.eves.push_back(one.eves[0]);
  const SolveResult a = plan_relay(one, PlannerOptions{}, PlanMode::kAlternating);
  const SolveResult b = plan_relay(twice, PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(a.success() && b.success()) << a.message << " / " << b.message;
  EXPECT_NEAR(b.evaluation.avg_secrecy_rate_bps_hz, a.evaluation.avg_secrecy_rate_bps_hz,
              1e-3 * a.evaluation.avg_secrecy_rate_bps_hz);
}

TEST(Eavesdroppers, ASecondEveElsewhereLowersTheOptimum) {
  const Scenario one = paper(4.0);
  Scenario two = one;
  two.eves.push_back(Vec3(1500, -200, 0));
  const SolveResult a = plan_relay(one, PlannerOptions{}, PlanMode::kAlternating);
  const SolveResult b = plan_relay(two, PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(a.success() && b.success()) << a.message << " / " << b.message;
  EXPECT_LT(b.evaluation.avg_secrecy_rate_bps_hz, a.evaluation.avg_secrecy_rate_bps_hz);
  EXPECT_TRUE(b.evaluation.feasible);
}

TEST(PaperScenario, FreeEndpointAlternatingBeatsStaticRelayAndDataFerrying) {
  Scenario s = paper(2.0);
  s.start.reset();
  s.end.reset();
  const SolveResult ao = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating);
  const SolveResult fixed_point = plan_relay(s, PlannerOptions{}, PlanMode::kStatic);
  const SolveResult ferry = plan_relay(s, PlannerOptions{}, PlanMode::kFerry);
  ASSERT_TRUE(ao.success() && fixed_point.success() && ferry.success())
      << ao.message << " / " << fixed_point.message << " / " << ferry.message;
  EXPECT_GT(ao.evaluation.avg_secrecy_rate_bps_hz, fixed_point.evaluation.avg_secrecy_rate_bps_hz)
      << "Fig. 3, first observation: mobile relaying beats static relaying";
  EXPECT_GT(ao.evaluation.avg_secrecy_rate_bps_hz, ferry.evaluation.avg_secrecy_rate_bps_hz)
      << "Fig. 3, third observation: AO beats data ferrying";
  EXPECT_TRUE(evaluate(s, fixed_point.plan).feasible && evaluate(s, ferry.plan).feasible);
}

TEST(JointNlp, NeverEndsBelowItsAlternatingWarmStartAndPassesTheEvaluator) {
  for (double horizon_s : {20.0, 60.0}) {
    Scenario s = paper(1.0);
    s.horizon_s = horizon_s;
    s.start.reset();
    s.end.reset();
    const SolveResult ao = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating);
    const SolveResult joint = plan_relay(s, PlannerOptions{}, PlanMode::kJoint);
    ASSERT_TRUE(ao.success() && joint.success()) << ao.message << " / " << joint.message;
    EXPECT_GE(joint.evaluation.secrecy_rate_bits_per_hz, ao.evaluation.secrecy_rate_bits_per_hz)
        << "T = " << horizon_s << ": " << joint.message;
    EXPECT_TRUE(evaluate(s, joint.plan).feasible) << "T = " << horizon_s;
    EXPECT_EQ(joint.history.back().stage, "joint") << "the joint step should improve a short horizon: " << joint.message;
  }
}

// relay_plan --config config/paper.yaml --mode joint: the exact problem from the AO plan gained
// 2.45 % (2.1616 -> 2.2146 bps/Hz) until issue 14's last-bit log1p change sent Ipopt's nonconvex
// path to its iteration cap, and the mode quietly returned the AO plan. A 1 % gain is the claim.
TEST(JointNlp, OnThePapersScenarioGainsOverTheAoPlanItStartsFrom) {
  Scenario s;
  PlannerOptions o;
  load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper.yaml", s, o);
  const SolveResult joint = plan_relay(s, o, PlanMode::kJoint);
  ASSERT_TRUE(joint.success()) << joint.message;
  // The AO plan it started from: the last iterate before the joint step.
  double ao_rate = joint.history.front().avg_secrecy_rate_bps_hz;
  for (const IterateRecord& r : joint.history)
    if (r.stage != "joint") ao_rate = r.avg_secrecy_rate_bps_hz;
  EXPECT_NEAR(ao_rate, 2.1616, 1e-4) << "AO's plan on paper.yaml";
  EXPECT_GE(joint.evaluation.avg_secrecy_rate_bps_hz, 1.01 * ao_rate) << joint.message;
  EXPECT_TRUE(evaluate(s, joint.plan).feasible) << evaluate(s, joint.plan).violations.worst();
}

// Issue 21 item 4: a joint solve that does not wander. The paper configs with their eve and Bob
// moved by up to 1e-12 relative (10 seeds each): the joint result stays within 1e-6 of the
// unperturbed rate and the joint step's Ipopt iterations within 2x their median. Over the whole
// plane Ipopt's path was chaotic: on paper.yaml (1e-9 relative) the iterations went 700 to 3200
// and one in six ended at the AO plan's rate (2.1616 for 2.2146); in trust regions
// (plan_search.cpp) it converges the same way each time. paper_free.yaml, whose free endpoints let
// the whole path slide, held only with smaller boxes there (12.5 m first, at most 50 m) and a box
// stopped at its cap no longer taken for a converged one: before, the clang sanitizer build sent
// 2 of 10 seeds short (2.2642 at the 1500-iteration cap, 2.2426 from a capped box that ended the
// loop); now 2.266931 every seed, 670..1064 iterations with gcc, 697..1030 with clang.
TEST(JointNlp, TinyInputPerturbationsChangeNeitherTheRateNorTheWork) {
  for (const char* config : {"paper", "paper_obstacles", "paper_free"}) {
    Scenario base;
    PlannerOptions o;
    load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + config + ".yaml", base, o);
    auto joint_iterations = [](const SolveResult& r) {
      int n = 0;
      for (const IterateRecord& row : r.history)
        if (row.stage == "joint") n += row.ipopt_iterations;
      return n;
    };
    const SolveResult reference = plan_relay(base, o, PlanMode::kJoint);
    ASSERT_TRUE(reference.success()) << config << ": " << reference.message;
    const double rate = reference.evaluation.avg_secrecy_rate_bps_hz;
    std::vector<int> iterations;
    std::string per_seed;  // "seed: rate/iterations", for the failure messages
    std::mt19937 rng(2112);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int seed = 0; seed < 10; ++seed) {
      Scenario s = base;
      for (Vec3& eve : s.eves) eve = eve.cwiseProduct(Vec3(1.0 + 1e-12 * u(rng), 1.0 + 1e-12 * u(rng), 1.0));
      s.bob.x() *= 1.0 + 1e-12 * u(rng);
      const SolveResult r = plan_relay(s, o, PlanMode::kJoint);
      ASSERT_TRUE(r.success()) << config << " seed " << seed << ": " << r.message;
      EXPECT_NEAR(r.evaluation.avg_secrecy_rate_bps_hz, rate, 1e-6) << config << " seed " << seed << ": " << r.message;
      iterations.push_back(joint_iterations(r));
      char row[64];
      std::snprintf(row, sizeof row, " %d: %.6f/%d", seed, r.evaluation.avg_secrecy_rate_bps_hz, iterations.back());
      per_seed += row;
    }
    std::vector<int> sorted = iterations;
    std::sort(sorted.begin(), sorted.end());
    const double median = 0.5 * (sorted[4] + sorted[5]);
    for (size_t k = 0; k < iterations.size(); ++k)
      EXPECT_LE(iterations[k], 2.0 * median) << config << " seed " << k << ": the joint step took " << iterations[k]
                                             << " Ipopt iterations, median " << median
                                             << "; per seed (rate/iterations):" << per_seed;
    std::printf("[ joint ] %s: rate %.6f, joint-step Ipopt iterations %d..%d (median %.0f); per seed:%s\n", config, rate,
                sorted.front(), sorted.back(), median, per_seed.c_str());
  }
}

// Fig. 3 on 2 s slots: at every T, AO >= static and ferry, joint >= AO; the static relay beats
// ferrying only where the trip barely fits, and ferrying gives 0 when it does not fit at all.
TEST(PaperSweep, RateVersusHorizonKeepsThePapersOrderAtEveryT) {
  for (double horizon_s : {20.0, 42.0, 60.0, 100.0, 160.0}) {
    Scenario s = paper(2.0);
    s.horizon_s = horizon_s;
    s.start.reset();
    s.end.reset();
    const double ao = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating).evaluation.avg_secrecy_rate_bps_hz;
    const double joint = plan_relay(s, PlannerOptions{}, PlanMode::kJoint).evaluation.avg_secrecy_rate_bps_hz;
    const SolveResult fixed_point = plan_relay(s, PlannerOptions{}, PlanMode::kStatic);
    const SolveResult ferry = plan_relay(s, PlannerOptions{}, PlanMode::kFerry);
    ASSERT_TRUE(fixed_point.success() && ferry.success()) << "T = " << horizon_s;
    const double st = fixed_point.evaluation.avg_secrecy_rate_bps_hz, fe = ferry.evaluation.avg_secrecy_rate_bps_hz;
    EXPECT_GE(ao, st) << "T = " << horizon_s;
    EXPECT_GE(ao, fe) << "T = " << horizon_s;
    EXPECT_GE(joint, ao - 1e-12) << "T = " << horizon_s;
    if (horizon_s < 40.0) {
      EXPECT_EQ(fe, 0.0) << "the 40 s trip does not fit in T = " << horizon_s;
    }
    if (horizon_s == 42.0) {
      EXPECT_GT(st, fe) << "the trip barely fits: static should beat ferrying";
    }
    if (horizon_s >= 100.0) {
      EXPECT_GT(fe, st) << "T = " << horizon_s;
    }
  }
}

TEST(MultiStart, TheBestOfSeveralStartsIsNeverBelowTheFirst) {
  Scenario s = paper(2.0);
  s.start.reset();
  s.end.reset();
  PlannerOptions one, three;
  one.starts = 1;
  three.starts = 3;
  const SolveResult a = plan_relay(s, one, PlanMode::kAlternating);
  const SolveResult b = plan_relay(s, three, PlanMode::kAlternating);
  ASSERT_TRUE(a.success() && b.success());
  EXPECT_GE(b.evaluation.secrecy_rate_bits_per_hz, a.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_NE(b.message.find("best of 3 starts"), std::string::npos) << b.message;
  EXPECT_EQ(multi_start_plans(s, 3).size(), 3u);
}

TEST(SolverTrouble, AnIterationCapOfOneNeverYieldsAnInfeasibleSuccess) {
  PlannerOptions options;
  options.ipopt_max_iterations = 1;
  for (PlanMode mode : {PlanMode::kTrajectory, PlanMode::kPower, PlanMode::kAlternating, PlanMode::kJoint}) {
    const SolveResult r = plan_relay(paper(4.0), options, mode);
    if (r.success()) {
      EXPECT_TRUE(evaluate(paper(4.0), r.plan).feasible) << to_string(mode);
    } else {
      EXPECT_EQ(r.status, SolveStatus::kInfeasible) << to_string(mode) << ": " << r.message;
    }
  }
}

// A tolerance no subproblem can meet (1e-30, with a small Ipopt cap): every step ends at the cap
// or "acceptable"; whatever comes back as a success is feasible, with and without no-fly zones.
TEST(SolverTrouble, AnUnreachableToleranceNeverYieldsAnInfeasibleSuccess) {
  PlannerOptions options;
  options.ipopt_tolerance = 1e-30;
  options.ipopt_max_iterations = 40;
  Scenario zoned = paper(4.0);
  zoned.no_fly_zones = {NoFlyZone::cylinder(Vec2(700, -20), 120.0)};
  int successes = 0;
  for (const Scenario& s : {paper(4.0), zoned}) {
    for (PlanMode mode : {PlanMode::kTrajectory, PlanMode::kPower, PlanMode::kAlternating, PlanMode::kJoint}) {
      const SolveResult r = plan_relay(s, options, mode);
      if (r.success()) {
        ++successes;
        const Evaluation e = evaluate(s, r.plan);
        EXPECT_TRUE(e.feasible) << to_string(mode) << ": " << e.violations.worst();
        EXPECT_EQ(e.no_fly_violation_m, 0.0) << to_string(mode);
      } else {
        EXPECT_FALSE(r.message.empty()) << to_string(mode);
      }
    }
  }
  // The feasible iterates reached before the caps are returned, not thrown away.
  EXPECT_GT(successes, 0);
}

TEST(SolverTrouble, TimeLimitReturnsTheBestFeasiblePlanSoFar) {
  PlannerOptions options;
  options.time_limit_s = 0.05;
  const SolveResult r = plan_relay(paper(0.25), options, PlanMode::kAlternating);
  EXPECT_TRUE(r.status == SolveStatus::kTimeLimit || r.status == SolveStatus::kInfeasible) << to_string(r.status);
  EXPECT_LT(r.solve_time_s, 5.0) << "the time limit was not honoured";
  if (r.success()) {
    EXPECT_TRUE(evaluate(paper(0.25), r.plan).feasible);
  }
}

TEST(SolverTrouble, CancellingFromTheProgressCallbackStopsTheSolve) {
  int calls = 0;
  const SolveResult r = plan_relay(paper(4.0), PlannerOptions{}, PlanMode::kAlternating,
                                   [&](const IterateRecord&) { return ++calls < 3; });
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(r.status == SolveStatus::kCancelled || r.status == SolveStatus::kInfeasible) << to_string(r.status);
}

TEST(Concurrency, FourThreadsPlanningAtOnceGetTheSameAnswerAsOne) {
  const Scenario s = paper(4.0);
  const double alone = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating).evaluation.avg_secrecy_rate_bps_hz;
  std::vector<double> rates(4, 0.0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { rates[i] = plan_relay(s, PlannerOptions{}, PlanMode::kAlternating).evaluation.avg_secrecy_rate_bps_hz; });
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(rates[i], alone) << "thread " << i;
}

}  // namespace
}  // namespace uav_relay_planner
