// The default mode "best" (issue 11): never below a plan it could have returned, monotone in the
// budgets, never a negative rate, never "no plan" with a free endpoint, and the metamorphic
// relations on seeded random scenarios (fast subset; scripts/campaign runs the long one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "uav_relay_planner/modes/best_plan.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/campaign/metamorphic.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/search/repair.h"
#include "../support/scenarios.h"

namespace urp = uav_relay_planner;
using urp::NoFlyZone;
using urp::PlanMode;
using urp::Vec2;

namespace {

using uav_relay_planner_test::describe;
using uav_relay_planner_test::paper_free;

double avg(const urp::SolveResult& r) { return r.evaluation.avg_secrecy_rate_bps_hz; }

}  // namespace

// Issue 11, bug 1: on the paper scenario with 1 s slots, AO's rate fell from 3.334 at 30 dBm to
// 2.101 at 60 dBm, although the 30 dBm plan is feasible at 60 dBm. The default mode's rate must
// not fall as both budgets rise, and at 60 dBm must reach at least that 30 dBm AO plan.
TEST(BestPlan, PowerSweepFrom10To60DbmIsNonDecreasing) {
  urp::Scenario s;
  s.slot_s = 1.0;
  double previous = -INFINITY, previous_dbm = 0.0;
  for (double dbm : {10.0, 20.0, 30.0, 35.0, 40.0, 50.0, 60.0}) {
    s.source_power_dbm = s.relay_power_dbm = dbm;
    const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::default_plan_mode());
    ASSERT_TRUE(r.success()) << dbm << " dBm: " << describe(r);
    EXPECT_GE(avg(r), previous - 1e-6) << "the rate fell from " << previous << " at " << previous_dbm << " dBm to "
                                        << avg(r) << " at " << dbm << " dBm: " << r.message;
    if (dbm == 60.0) {
      EXPECT_GE(avg(r), 3.334) << "below AO's 30 dBm plan, which is feasible here: " << r.message;
    }
    previous = avg(r);
    previous_dbm = dbm;
  }
}

// Issue 11, bug 2: an Eve 50 m above the ground under Bob out-hears Bob everywhere near him; AO
// returned -0.0095 bits/s/Hz as a success. A silent relay (rate 0) is always feasible and better.
// Issue 21 item 3: only the shape of a lower rung's plan is carried up, so AO at a continuation
// rung below the scenario stops at a relative gain of kRungRelativeTolerance (or the caller's, if
// looser): on config/paper.yaml the lowest rung is exactly mode ao at that SNR with that
// tolerance, and ran 24 outer iterations at the default 1e-4 before.
TEST(BestPlan, ContinuationRungsBelowTheScenarioStopAtTheLooserRungTolerance) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper.yaml", s, o);
  urp::Scenario lowest = s;
  lowest.ref_snr_db -= urp::kContinuationRungs * urp::kContinuationStepDb;
  const std::string rung = "continuation (" + urp::format_number(lowest.ref_snr_db) + " dB)";
  for (double caller_tolerance : {o.relative_tolerance, 1e-1}) {
    urp::PlannerOptions caller = o;
    caller.relative_tolerance = caller_tolerance;
    int rung_outer = -1;
    const urp::SolveResult best = urp::plan_best(s, caller, [&](const urp::IterateRecord& row) {
      if (row.member == rung) rung_outer = std::max(rung_outer, row.outer);
      return true;
    });
    ASSERT_TRUE(best.success()) << best.message;
    urp::PlannerOptions at_rung = caller, tight = caller;
    at_rung.relative_tolerance = std::max(caller_tolerance, urp::kRungRelativeTolerance);
    const urp::SolveResult ao_at_rung = urp::plan_relay(lowest, at_rung, PlanMode::kAlternating);
    EXPECT_EQ(rung_outer, ao_at_rung.iterations)
        << rung << " with the caller's tolerance " << caller_tolerance << ": not AO at relative tolerance "
        << at_rung.relative_tolerance;
    if (caller_tolerance < urp::kRungRelativeTolerance) {
      const urp::SolveResult ao_tight = urp::plan_relay(lowest, tight, PlanMode::kAlternating);
      EXPECT_LT(rung_outer, ao_tight.iterations) << rung << ": no cheaper than AO at the caller's " << caller_tolerance;
    }
  }
}

TEST(BestPlan, NeverReturnsANegativeSecrecyRate) {
  urp::Scenario s;
  s.eves = {urp::Vec3(2000.0, 0.0, 50.0)};
  s.slot_s = 2.0;
  for (double snr_db : {80.0, 200.0}) {
    s.ref_snr_db = snr_db;
    const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::default_plan_mode());
    ASSERT_TRUE(r.success()) << describe(r);
    EXPECT_GE(r.evaluation.secrecy_rate_bits_per_hz, 0.0) << "ref_snr_db " << snr_db << ": " << describe(r);
  }
}

// The portfolio returns at least each cheap candidate and its own AO plan, on fixed and on free
// endpoints, and its plan passes the evaluator.
TEST(BestPlan, IsAtLeastAoStaticFerryAndTheSilentRelay) {
  urp::Scenario fixed;
  fixed.slot_s = 1.0;
  for (const urp::Scenario& s : {fixed, paper_free(60.0, 1.0)}) {
    const urp::SolveResult best = urp::plan_relay(s, urp::PlannerOptions{}, PlanMode::kBest);
    ASSERT_TRUE(best.success()) << describe(best);
    EXPECT_TRUE(urp::evaluate(s, best.plan).feasible) << describe(best);
    EXPECT_GE(avg(best), 0.0) << describe(best);
    const urp::SolveResult ao = urp::plan_relay(s, urp::PlannerOptions{}, PlanMode::kAlternating);
    EXPECT_GE(avg(best), avg(ao) - 1e-9) << "AO gave " << avg(ao) << "; best: " << describe(best);
    if (s.start) continue;
    for (PlanMode baseline : {PlanMode::kStatic, PlanMode::kFerry}) {
      const urp::SolveResult b = urp::plan_relay(s, urp::PlannerOptions{}, baseline);
      EXPECT_GE(avg(best), avg(b) - 1e-9) << urp::to_string(baseline) << " gave " << avg(b) << "; " << describe(best);
    }
  }
}

// Silencing the relay where the strongest eve hears the UAV at least as well as Bob zeroes a
// non-positive secrecy term per slot and only loosens both causality chains.
TEST(BestPlan, SilencingTheOverheardRelayKeepsFeasibilityAndNeverLowersTheRate) {
  urp::Scenario s;
  s.slot_s = 1.0;
  s.eves = {urp::Vec3(1600.0, -150.0, 0.0)};  // near the fixed end: the last slots are overheard
  const urp::SolveResult ao = urp::plan_relay(s, urp::PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(ao.success()) << describe(ao);
  const urp::Plan silenced = urp::silence_overheard_relay(s, ao.plan);
  int silent_slots = 0;
  for (int n = 0; n < silenced.slots(); ++n) silent_slots += silenced.relay_power_w[n] == 0.0 && ao.plan.relay_power_w[n] > 0.0;
  const urp::Evaluation e = urp::evaluate(s, silenced);
  EXPECT_TRUE(e.feasible) << "silencing broke " << e.violations.worst();
  EXPECT_GE(e.secrecy_rate_bits_per_hz, ao.evaluation.secrecy_rate_bits_per_hz - 1e-12)
      << silent_slots << " slots silenced";
}

// Mesh continuation: a 200-slot plan carried onto 800 slots keeps every fine move within V (both
// endpoints fixed: the fine flight is 0.375 s shorter), the budgets, and almost all of its rate.
TEST(BestPlan, InterpolatedCoarsePlanIsFeasibleOnTheFineMesh) {
  urp::Scenario coarse, fine;
  fine.slot_s = 0.125;
  const urp::SolveResult ao = urp::plan_relay(coarse, urp::PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(ao.success()) << describe(ao);
  urp::Plan plan = urp::interpolate_plan(coarse, ao.plan, fine);
  const urp::Evaluation raw = urp::evaluate(fine, plan);
  for (const char* family : {"mobility", "start", "end", "source_budget", "relay_budget", "nonnegativity"})
    EXPECT_LE(raw.violations.at(family), urp::kFeasibilityTolerance) << family << "; worst: " << raw.violations.worst();
  urp::scale_relay_power_to_feasible(fine, plan);
  const urp::Evaluation e = urp::evaluate(fine, plan);
  EXPECT_TRUE(e.feasible) << e.violations.worst();
  EXPECT_GT(e.avg_secrecy_rate_bps_hz, 0.99 * avg(ao)) << "coarse " << avg(ao) << ", fine " << e.avg_secrecy_rate_bps_hz;
}

// ----- issue 11, bug 3: no false "infeasible" with a zone ------------------------------------

// The repro: free endpoints, T = 20 s and 40 s, a 10 m zone 5 km away. The shrunk straight line is
// exactly moves * V long; it used to be cut into moves + 1 moves and rejected.
TEST(FreeEndpointZones, AFarZoneDoesNotMakeTheShrunkLineInfeasible) {
  for (double horizon_s : {20.0, 40.0}) {
    urp::Scenario s = paper_free(horizon_s, 0.5);
    s.no_fly_zones = {NoFlyZone::cylinder(Vec2(5000, 5000), 10.0)};
    const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::default_plan_mode());
    EXPECT_TRUE(r.success()) << "T = " << horizon_s << " s: " << describe(r);
    s.no_fly_zones.clear();
    const urp::SolveResult without = urp::plan_relay(s, urp::PlannerOptions{}, urp::default_plan_mode());
    EXPECT_NEAR(avg(r), avg(without), 1e-6) << "an irrelevant zone changed the plan";
  }
}

// A huge flight area, and fixed endpoints exactly at the reach (5050 m in 101 moves of 50 m) with a
// far zone: both used to fail the same way.
TEST(FreeEndpointZones, HugeFlightAreaAndEndpointsAtExactlyTheReachArePlanned) {
  urp::Scenario area = paper_free(20.0, 0.5);
  area.flight_area = urp::FlightArea{Vec2(-1e6, -1e6), Vec2(1e6, 1e6)};
  const urp::SolveResult a = urp::plan_relay(area, urp::PlannerOptions{}, PlanMode::kAlternating);
  EXPECT_TRUE(a.success()) << describe(a);
  urp::Scenario reach;
  reach.slot_s = 1.0;
  reach.start = Vec2(0, 0);
  reach.end = Vec2(5050, 0);
  reach.no_fly_zones = {NoFlyZone::cylinder(Vec2(3000, 3000), 10.0)};
  const urp::SolveResult r = urp::plan_relay(reach, urp::PlannerOptions{}, PlanMode::kAlternating);
  EXPECT_TRUE(r.success()) << describe(r);
}

// Seeded zones, far and near the Alice-Bob segment (never over Alice or Bob), with both endpoints
// free or one fixed: hovering at a clear point is always feasible, so there is always a plan.
TEST(FreeEndpointZones, SeededFarAndNearZonesAlwaysGiveAPlan) {
  std::mt19937 rng(11);
  auto uniform = [&rng](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  for (int i = 0; i < 12; ++i) {
    urp::Scenario s = paper_free(i % 2 ? 20.0 : 40.0, 0.5);
    const bool near = i % 3 != 0;
    const Vec2 center = near ? Vec2(uniform(300, 1700), uniform(-300, 300)) : Vec2(uniform(-8000, 8000), uniform(4000, 8000));
    s.no_fly_zones = {NoFlyZone::cylinder(center, near ? uniform(50, 600) : uniform(10, 500))};
    if (i % 4 == 3) s.start = Vec2(center.x(), center.y() + s.no_fly_zones[0].radius_m + 60.0);  // one fixed endpoint
    const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, PlanMode::kAlternating);
    EXPECT_TRUE(r.success()) << "zone " << i << " at (" << center.x() << ", " << center.y() << ") r "
                             << s.no_fly_zones[0].radius_m << ": " << describe(r);
  }
}

// Issue 20, item 10: one zone of radius 12 km around (1000, 0) covers Alice, Bob and the whole
// default line; the clear-point search stopped at 400 rings of V dt = 25 m ("no clear point near
// the default start"), though hovering outside the zone is a feasible plan.
TEST(FreeEndpointZones, AZoneBiggerThanTheRingSearchStillGivesAHoverPlan) {
  urp::Scenario s = paper_free(100.0, 0.5);
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(1000, 0), 12000.0)};
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, PlanMode::kAlternating);
  ASSERT_TRUE(r.success()) << describe(r);
  EXPECT_TRUE(urp::evaluate(s, r.plan).feasible) << describe(r);
  EXPECT_GE(avg(r), 0.0) << describe(r);
}

// A wall across the whole Alice-Bob gap with T = 20 s: no obstacle-free path fits, but the free
// endpoints still allow hovering at a clear point.
TEST(FreeEndpointZones, NoPathFitsButHoveringIsStillAPlan) {
  urp::Scenario s = paper_free(20.0, 0.5);
  s.no_fly_zones = {NoFlyZone::polygon({Vec2(950, -3000), Vec2(1050, -3000), Vec2(1050, 3000), Vec2(950, 3000)})};
  const urp::SolveResult r = urp::plan_relay(s, urp::PlannerOptions{}, urp::default_plan_mode());
  EXPECT_TRUE(r.success()) << describe(r);
  EXPECT_GE(avg(r), 0.0) << describe(r);
}

// ----- metamorphic relations (fast subset of scripts/campaign) -------------------------------

// Seeded random scenarios (0.5-3 km, 1-3 eves, fixed or free endpoints, budgets 0-30 dBm, 60-150
// slots): +10 dB budgets, 1.5x speed and +20 dB SNR never lower the default mode's rate; it is at
// least 0, the static relay, the ferry and its own plan with the overheard relay silenced. Seeds 8
// and 13 are two that AO (the old default) breaks in `scripts/campaign 20 --mode ao`: +20 dB
// ref_snr_db gave 0.503 instead of at least 1.222 (seed 8), and silencing its overheard relay slots
// raised its plan from 1.7224 to 1.7252 (seed 13).
TEST(Metamorphic, DefaultModeKeepsEveryRelationOnSeededScenarios) {
  for (unsigned seed : {8u, 13u}) {
    const urp::Scenario s = urp::random_scenario(seed);
    const urp::RelationReport report = urp::check_relations(s, urp::PlannerOptions{}, urp::default_plan_mode());
    EXPECT_EQ(report.failures(), "") << "seed " << seed << " (N = " << s.slots() << ", "
                                     << (s.start ? "fixed" : "free") << " endpoints)";
  }
}

// Issue 20, monotone at any SNR: on the paper scenario with 2 s slots the default mode gave 4.628718
// bps/Hz at ref_snr_db 130 and 4.546310 at 140 (-1.8 %): the SNR continuation carried only AO's
// plan up from two rungs below, not the best plan of 130 dB, although that plan with every power
// scaled by 0.1 has the very same rates at 140 dB. Claim: over ref_snr_db 80..200 dB and both
// budgets -20..60 dBm (steps of 10) the rate never falls, and the result at each SNR is never below
// the default's own result at any whole number of 10 dB steps lower (the ladder, best_plan.h).
TEST(BestPlan, MonotoneAtAnySnrAndBudgetOnThePaperScenario) {
  urp::Scenario s;
  s.slot_s = 2.0;
  for (const urp::Relation& r : urp::check_sweep_relations(s, urp::PlannerOptions{}, urp::default_plan_mode()))
    EXPECT_TRUE(r.holds) << r.name << ": a step gave " << r.result << " after " << r.bound;
}

// The ladder's construction, checked directly: at 150 dB the rung at 140 dB is exactly the default
// mode's own plan at 140 dB (the same winner and rate in the message), carried up, so 150 dB is at
// least 140 dB up to the rounding of the power scaling.
TEST(BestPlan, ALadderRungIsTheDefaultModesOwnPlanAtThatSnr) {
  urp::Scenario s;
  s.slot_s = 2.0;
  s.ref_snr_db = 140.0;
  const urp::SolveResult at_140 = urp::plan_best(s, urp::PlannerOptions{});
  s.ref_snr_db = 150.0;
  const urp::SolveResult at_150 = urp::plan_best(s, urp::PlannerOptions{});
  ASSERT_TRUE(at_140.success() && at_150.success()) << at_140.message << " / " << at_150.message;
  const std::string winner = at_140.message.substr(0, at_140.message.find(" (")).substr(std::string("best of the portfolio: ").size());
  char rung[160];
  std::snprintf(rung, sizeof rung, "rung 140 dB: %s %.6g;", winner.c_str(), at_140.evaluation.avg_guaranteed_secrecy_rate_bps_hz);
  EXPECT_NE(at_150.message.find(rung), std::string::npos) << "expected \"" << rung << "\" in: " << at_150.message;
  EXPECT_GE(at_150.evaluation.avg_secrecy_rate_bps_hz, at_140.evaluation.avg_secrecy_rate_bps_hz * (1.0 - 1e-12))
      << at_150.message;
}

// Seeded random scenes (short: 20-30 slots) over the same sweeps; scripts/campaign runs them on
// every scene of the long form.
TEST(Metamorphic, DefaultModeIsMonotoneInSnrAndBudgetsOnSeededScenarios) {
  urp::RandomScenarioOptions short_scenes;
  short_scenes.min_slots = 20;
  short_scenes.max_slots = 30;
  for (unsigned seed : {3u, 5u}) {
    const urp::Scenario s = urp::random_scenario(seed, short_scenes);
    for (const urp::Relation& r : urp::check_sweep_relations(s, urp::PlannerOptions{}, urp::default_plan_mode()))
      EXPECT_TRUE(r.holds) << "seed " << seed << ", " << r.name << ": a step gave " << r.result << " after " << r.bound;
  }
}
