// Eavesdroppers known only up to a disk (issue 13): the worst-case model, the guarantee, the
// fixed-position and Monte Carlo reports, the YAML form, and robust planning on the issue's
// public example and on seeded scenarios.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/robust_report.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace uav_relay_planner {
namespace {

const double kPi = std::acos(-1.0);

// The public example: Alice (0,0,0), Bob (1800,0,0), eve estimated at (1550,-180,0), free
// endpoints, T = 90 s, Vmax 40 m/s, 10 dBm, 80 dB. Tests use 2 s slots (N = 45) to stay quick;
// the README's numbers use the 0.5 s.
Scenario public_example(double radius_m, double slot_s = 2.0) {
  Scenario s;
  s.bob = Vec3(1800, 0, 0);
  s.eves = {Vec3(1550, -180, 0)};
  s.eve_uncertainty_m = {radius_m};
  s.horizon_s = 90;
  s.slot_s = slot_s;
  s.max_speed_mps = 40;
  s.start.reset();
  s.end.reset();
  return s;
}

Scenario exact(Scenario s) {
  s.eve_uncertainty_m.clear();
  return s;
}

// The crude robust plan: 16 exactly known eves on each disk's circle (only for one uncertain eve).
Scenario sixteen_on_the_circle(const Scenario& s) {
  Scenario c = exact(s);
  c.eves.clear();
  for (int j = 0; j < 16; ++j) {
    const double a = 2.0 * kPi * j / 16;
    c.eves.push_back(s.eves[0] + s.eve_radius_m(0) * Vec3(std::cos(a), std::sin(a), 0.0));
  }
  return c;
}

// Seeded scenarios of our own: Bob and the eve placed at random around the Alice-Bob line.
Scenario seeded_scenario(unsigned seed, double radius_m) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s = public_example(radius_m, 4.0);
  s.bob = Vec3(1400 + 600 * u(rng), -200 + 400 * u(rng), 0);
  s.eves = {Vec3(300 + 1200 * u(rng), -400 + 800 * u(rng), 0)};
  s.horizon_s = 60 + 60 * u(rng);
  return s;
}

double guaranteed(const Scenario& s, const Plan& p) { return evaluate(s, p).avg_guaranteed_secrecy_rate_bps_hz; }

SolveResult joint(const Scenario& s) { return plan_relay(s, PlannerOptions{}, PlanMode::kJoint); }

// The nominal joint plan of the public example (any radius gives the same exact scenario), once.
const SolveResult& nominal_public() {
  static const SolveResult nominal = joint(exact(public_example(0.0)));
  return nominal;
}

// Robust joint plans of the public example, computed once per radius and shared by the tests.
const SolveResult& robust_public(double radius_m) {
  static std::map<double, SolveResult> cache;
  auto it = cache.find(radius_m);
  if (it == cache.end()) it = cache.emplace(radius_m, joint(public_example(radius_m))).first;
  return it->second;
}

TEST(EveDisk, TheWorstCaseIsTheDiskPointNearestTheUav) {
  const EveDisk disk(Vec3(100, 0, 20), 120.0, 30.0);  // h = 100
  EXPECT_DOUBLE_EQ(disk.gap_m(Vec2(200, 0)), 70.0) << "70 m beyond the rim";
  EXPECT_DOUBLE_EQ(disk.worst_distance_sq_m2(Vec2(100, 200)), 170.0 * 170.0 + 100.0 * 100.0);
  EXPECT_EQ(disk.gap_sq_m2(Vec2(110, 10)), 0.0) << "over the disk the eve may be right below";
  EXPECT_EQ(disk.nearest_point(Vec2(110, 10)), Vec2(110, 10));
  EXPECT_TRUE(disk.nearest_point(Vec2(100, 200)).isApprox(Vec2(100, 30)));
  // r = 0 is the exactly known eve, to the last bit.
  const EveDisk point(Vec3(100, 0, 20), 120.0, 0.0);
  const GroundLink link(Vec3(100, 0, 20), 120.0);
  const Vec2 q(317.3, -41.9);
  EXPECT_EQ(point.worst_distance_sq_m2(q), link.distance_sq_m2(q));
}

TEST(EveDisk, TheTangentOfTheSquaredGapIsAGlobalLowerBound) {
  const EveDisk disk(Vec3(0, 0, 0), 100.0, 50.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-300, 300);
  for (int i = 0; i < 200; ++i) {
    const Vec2 q0(coord(rng), coord(rng));
    const EveDisk::Tangent t = disk.gap_sq_tangent(q0);
    EXPECT_NEAR(t.value, disk.gap_sq_m2(q0), 1e-9 * (1 + t.value)) << "tangent touches at q0";
    for (int j = 0; j < 20; ++j) {
      const Vec2 q(coord(rng), coord(rng));
      ASSERT_LE(t.value + t.gradient.dot(q - q0), disk.gap_sq_m2(q) + 1e-7)
          << "tangent at (" << q0.transpose() << ") above s^2 at (" << q.transpose() << ")";
    }
  }
}

TEST(Guarantee, EqualsTheNominalRateAtRadiusZeroAndFallsAsTheDiskGrows) {
  const SolveResult& nominal = nominal_public();
  ASSERT_TRUE(nominal.success()) << nominal.message;
  const Evaluation at_zero = evaluate(public_example(0.0), nominal.plan);
  EXPECT_EQ(at_zero.guaranteed_secrecy_rate_bits_per_hz, at_zero.secrecy_rate_bits_per_hz);
  double previous = at_zero.avg_guaranteed_secrecy_rate_bps_hz;
  for (double r : {25.0, 50.0, 100.0, 200.0, 300.0}) {
    const Evaluation e = evaluate(public_example(r), nominal.plan);
    EXPECT_EQ(e.secrecy_rate_bits_per_hz, at_zero.secrecy_rate_bits_per_hz) << "the nominal rate ignores r";
    EXPECT_LT(e.avg_guaranteed_secrecy_rate_bps_hz, previous) << "r = " << r;
    previous = e.avg_guaranteed_secrecy_rate_bps_hz;
  }
}

TEST(Guarantee, NoMonteCarloSampleNorTheFixedWorstCaseFallsBelowIt) {
  for (double r : {100.0, 200.0}) {
    const Scenario s = public_example(r);
    const Plan& plan = robust_public(r).plan;
    const double g = guaranteed(s, plan);
    RobustReportOptions o;
    o.monte_carlo_samples = 2000;
    o.seed = 7;
    const MonteCarloSummary mc = monte_carlo_secrecy(s, plan, o);
    EXPECT_GE(mc.min_bps_hz, g) << "a sample at r = " << r << " fell below the guarantee";
    EXPECT_LE(mc.min_bps_hz, mc.p5_bps_hz);
    EXPECT_LE(mc.p5_bps_hz, mc.p50_bps_hz);
    EXPECT_LE(mc.p50_bps_hz, mc.max_bps_hz);
    const FixedWorstCase fixed = fixed_position_worst_case(s, plan, o);
    EXPECT_GE(fixed.avg_secrecy_rate_bps_hz, g) << "an eve held still sees no more than the per-slot worst case";
    EXPECT_LE(fixed.avg_secrecy_rate_bps_hz, mc.min_bps_hz + 1e-12) << "the search beats random draws";
    EXPECT_LE((fixed.eve_positions[0] - s.eves[0]).head<2>().norm(), r * (1 + 1e-12)) << "inside the disk";
    EXPECT_EQ(fixed.eve_positions[0].z(), s.eves[0].z());
  }
}

TEST(Guarantee, MonteCarloIsRepeatableForASeed) {
  const Scenario s = public_example(100);
  const Plan& plan = robust_public(100).plan;
  RobustReportOptions o;
  o.monte_carlo_samples = 200;
  EXPECT_EQ(monte_carlo_secrecy(s, plan, o).mean_bps_hz, monte_carlo_secrecy(s, plan, o).mean_bps_hz);
  o.monte_carlo_samples = 0;
  EXPECT_THROW(monte_carlo_secrecy(s, plan, o), InputError);
}

TEST(RobustPlan, RadiusZeroIsTodaysPlanNumberForNumber) {
  const SolveResult &a = robust_public(0.0), &b = nominal_public();  // radius 0 given vs none
  ASSERT_TRUE(a.success());
  EXPECT_EQ(a.plan.x_m, b.plan.x_m);
  EXPECT_EQ(a.plan.relay_power_w, b.plan.relay_power_w);
  EXPECT_EQ(a.evaluation.secrecy_rate_bits_per_hz, b.evaluation.secrecy_rate_bits_per_hz);
}

// The claim of the issue: the robust plan guarantees at least what the nominal plan does (it is a
// candidate) and at least the 16-eves-on-the-circle plan, within 1 %.
void expect_robust_beats_nominal_and_the_circle(const Scenario& s, const SolveResult& robust, const SolveResult& nominal,
                                                 const std::string& what) {
  ASSERT_TRUE(robust.success()) << what << ": " << robust.message;
  EXPECT_TRUE(robust.evaluation.feasible) << what << ": " << robust.evaluation.violations.worst();
  const double g = robust.evaluation.avg_guaranteed_secrecy_rate_bps_hz;
  ASSERT_TRUE(nominal.success()) << what;
  EXPECT_GE(g, guaranteed(s, nominal.plan) - 1e-12) << what << ": robust below the nominal plan's guarantee";
  const SolveResult circle = joint(sixteen_on_the_circle(s));
  ASSERT_TRUE(circle.success()) << what;
  EXPECT_GE(g, 0.99 * guaranteed(s, circle.plan)) << what << ": robust more than 1 % below the 16-eve plan ("
                                                  << guaranteed(s, circle.plan) << ")";
}

TEST(RobustPlan, PublicExampleBeatsTheNominalPlanAndSixteenEvesOnTheCircle) {
  for (double r : {100.0, 200.0})
    expect_robust_beats_nominal_and_the_circle(public_example(r), robust_public(r), nominal_public(),
                                               "r = " + std::to_string(r));
}

TEST(RobustPlan, SeededScenariosBeatTheNominalPlanAndSixteenEvesOnTheCircle) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const Scenario s = seeded_scenario(seed, 60.0 + 40.0 * (seed % 3));
    expect_robust_beats_nominal_and_the_circle(s, joint(s), joint(exact(s)), "seed " + std::to_string(seed));
  }
}

TEST(RobustPlan, TheGuaranteeIsNonIncreasingInTheRadius) {
  double previous = robust_public(0.0).evaluation.avg_guaranteed_secrecy_rate_bps_hz;
  for (double r : {50.0, 100.0, 150.0, 200.0}) {
    const double g = robust_public(r).evaluation.avg_guaranteed_secrecy_rate_bps_hz;
    EXPECT_LE(g, previous + 1e-12) << "robust guarantee rose from r - 50 to r = " << r;
    previous = g;
  }
}

TEST(RobustPlan, APathAcrossTheDiskHasNoNanAndItsGuaranteeUsesTheEveBelow) {
  // The UAV must start over the disk and cross it: s = 0 in the first slots.
  Scenario s = public_example(150.0);
  s.eves = {Vec3(300, 0, 0)};
  s.start = Vec2(300, 0);
  s.horizon_s = 60;
  const SolveResult r = joint(s);
  ASSERT_TRUE(r.success()) << r.message;
  EXPECT_TRUE(std::isfinite(r.evaluation.guaranteed_secrecy_rate_bits_per_hz));
  const EveDisk disk(s, 0);
  int over = 0;
  for (int n = 0; n < r.plan.slots(); ++n) {
    if (disk.gap_m(r.plan.position(n)) > 0.0) continue;
    ++over;
    const double pr = r.plan.relay_power_w[n];
    EXPECT_EQ(r.evaluation.rate_eve_guaranteed_each[0][n], link_rate(pr, s.ref_snr(), disk.vertical_sq_m2))
        << "slot " << n << " is over the disk: the worst eve is right below";
  }
  EXPECT_GT(over, 0) << "the path never crossed the disk";
}

TEST(RobustYaml, AnEveMayCarryAnUncertaintyRadius) {
  Scenario s;
  PlannerOptions o;
  const std::string nodes = "alice: [0, 0, 0]\nbob: [2000, 0, 0]\n";
  load_scenario_string(nodes + "eves: [[1000, 100, 0], {position: [1500, -180, 0], uncertainty_radius_m: 120}]", s, o);
  ASSERT_EQ(s.eves.size(), 2u);
  EXPECT_EQ(s.eves[1], Vec3(1500, -180, 0));
  EXPECT_EQ(s.eve_radius_m(0), 0.0);
  EXPECT_EQ(s.eve_radius_m(1), 120.0);
  load_scenario_string(nodes + "eves: [[1000, 100, 0]]", s, o);
  EXPECT_TRUE(s.eve_uncertainty_m.empty()) << "the plain form keeps the exact scenario";
  auto error = [&](const std::string& yaml) {
    Scenario s2;
    PlannerOptions o2;
    try {
      load_scenario_string(nodes + yaml, s2, o2);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("eves: [{position: [1, 2, 0], uncertainty_radius_m: -1}]").find("eves[0].uncertainty_radius_m"),
            std::string::npos);
  EXPECT_NE(error("eves: [{position: [1, 2, 0], uncertainty_radius_m: .nan}]").find("finite"), std::string::npos);
  EXPECT_NE(error("eves: [{uncertainty_radius_m: 5}]").find("position"), std::string::npos);
  EXPECT_NE(error("eves: [{position: [1, 2, 0], radius: 5}]").find("radius"), std::string::npos);
  EXPECT_NE(error("eves: [{position: [1, 2], uncertainty_radius_m: 5}]").find("eves[0].position"), std::string::npos);
  Scenario bad;
  bad.eve_uncertainty_m = {1.0, 2.0};
  EXPECT_THROW(validate(bad), InputError) << "one radius per eve";
}

}  // namespace
}  // namespace uav_relay_planner
