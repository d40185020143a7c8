// The flight reference (flight/reference.h): a plan becomes a curve a quadrotor can fly.
// Scenario: config/quadrotor.yaml (the paper's scene, 15 m/s, 4 m/s^2, 1 rad/s, at rest at both
// ends), planned once in mode ao; hand-made plans for yaw, hover and clock checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace urp = uav_relay_planner;

namespace {

urp::Scenario load(const std::string& name, urp::PlannerOptions* options = nullptr,
                   const std::vector<std::string>& overrides = {}) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + name, s, o, overrides);
  if (options) *options = o;
  return s;
}

// One ao plan of the quadrotor scenario, shared by the tests that need a real plan.
const urp::SolveResult& quadrotor_plan() {
  static const urp::SolveResult result = [] {
    urp::PlannerOptions o;
    const urp::Scenario s = load("quadrotor.yaml", &o);
    return urp::plan_relay(s, o, urp::PlanMode::kAlternating);
  }();
  return result;
}

}  // namespace

TEST(FlightReference, QuadrotorPlanIsFlyableAndKeepsItsSecrecy) {
  const urp::Scenario s = load("quadrotor.yaml");
  const urp::SolveResult& r = quadrotor_plan();
  ASSERT_TRUE(r.evaluation.feasible) << r.message;
  const urp::FlightReference ref(s, r.plan);
  const auto samples = urp::sample_reference(s, ref);
  const urp::ReferenceReport rep = urp::report_reference(s, r.plan, ref, samples, r.evaluation.avg_secrecy_rate_bps_hz);
  EXPECT_LE(rep.worst_accel_mps2, *s.max_accel_mps2 + 1e-6) << "the reference's acceleration is the plan's";
  EXPECT_LE(rep.worst_speed_mps, s.max_speed_mps + 1e-6);
  EXPECT_EQ(rep.start_speed_mps, 0.0) << "the quadrotor leaves the start at rest";
  EXPECT_LE(samples.back().velocity_mps.norm(), 1e-9) << "and arrives at rest";
  EXPECT_LE(rep.worst_yaw_rate_radps, s.vehicle.max_yaw_rate_radps + 1e-9);
  EXPECT_NEAR(rep.secrecy_ratio, 1.0, 0.005) << "reference " << rep.avg_secrecy_rate_bps_hz << " vs plan "
                                             << r.evaluation.avg_secrecy_rate_bps_hz;
  EXPECT_LE(rep.max_deviation_m, *s.max_accel_mps2 * s.slot_s * s.slot_s / 8.0 + 1e-9) << "within a dt^2 / 8";
  EXPECT_NEAR(samples[1].t_s - samples[0].t_s, 1.0 / s.vehicle.setpoint_rate_hz, 1e-12);
}

TEST(FlightReference, VelocityAndAccelerationAreTheDerivativesOfThePosition) {
  const urp::Scenario s = load("quadrotor.yaml");
  const urp::FlightReference ref(s, quadrotor_plan().plan);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(0.0, ref.duration_s());
  const double h = 1e-5;
  for (int i = 0; i < 200; ++i) {
    double t = at(rng);
    if (std::abs(std::remainder(t, s.slot_s)) < 10 * h) t += 20 * h;  // off a knot (the acceleration jumps there)
    const urp::Vec3 fd_v = (ref.position(t + h) - ref.position(t - h)) / (2 * h);
    const urp::Vec3 fd_a = (ref.velocity(t + h) - ref.velocity(t - h)) / (2 * h);
    EXPECT_LE((fd_v - ref.velocity(t)).norm(), 1e-4) << "t = " << t;
    EXPECT_LE((fd_a - ref.accel(t)).norm(), 1e-4) << "t = " << t;
  }
  // C1: the velocity is continuous at every knot.
  for (int k = 1; k < static_cast<int>(ref.duration_s() / s.slot_s); ++k) {
    const double t = k * s.slot_s;
    EXPECT_LE((ref.velocity(t - 1e-9) - ref.velocity(t + 1e-9)).norm(), 1e-6) << "knot " << k;
  }
}

TEST(FlightReference, HalfSlotVelocityIsTheSegmentVelocityNotACentralDifference) {
  // The piecewise-linear flight and the reference agree at each move's middle, in position and
  // velocity; a hover point carries no velocity.
  urp::Scenario s = load("quadrotor.yaml");
  urp::Plan plan = urp::initial_plan(s);
  for (int n = 0; n < plan.slots(); ++n) plan.set_position(n, n < 100 ? urp::Vec2(200.0 + 7.0 * n, -100.0) : urp::Vec2(893.0, -100.0));
  s.end.reset();
  const urp::FlightReference ref(s, plan);
  const std::vector<urp::Vec2> path = urp::flown_path(s, plan);
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const double t = (k + 1.0) * s.slot_s;  // the knot between waypoints k and k + 1
    const urp::Vec2 segment = (path[k + 1] - path[k]) / s.slot_s;
    EXPECT_LE((ref.velocity(t).head<2>() - segment).norm(), 1e-9) << "move " << k;
    EXPECT_LE((ref.position(t).head<2>() - 0.5 * (path[k] + path[k + 1])).norm(), 1e-9) << "move " << k;
  }
  EXPECT_LE(ref.velocity(150 * s.slot_s).norm(), 1e-9) << "hovering";
}

TEST(FlightReference, HoveringNeverTurnsTheYaw) {
  // Solver noise while hovering (1.7e-5 m moves) turned the old heading by up to 173 degrees.
  urp::Scenario s = load("quadrotor.yaml");
  s.start.reset();
  s.end.reset();
  urp::Plan plan = urp::initial_plan(s);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.7e-5);
  for (int n = 0; n < plan.slots(); ++n) plan.set_position(n, urp::Vec2(1000.0 + noise(rng), 50.0 + noise(rng)));
  const urp::FlightReference ref(s, plan);
  const auto samples = urp::sample_reference(s, ref);
  for (const auto& x : samples) {
    EXPECT_EQ(x.yaw_rad, samples.front().yaw_rad) << "t = " << x.t_s;
    EXPECT_EQ(x.yaw_rate_radps, 0.0) << "t = " << x.t_s;
  }
}

TEST(FlightReference, YawPoliciesAreRateLimitedAndFillTheRate) {
  urp::Scenario s = load("quadrotor.yaml");
  const urp::SolveResult& r = quadrotor_plan();
  for (urp::YawPolicy policy : {urp::YawPolicy::kMotion, urp::YawPolicy::kFixed, urp::YawPolicy::kFaceBob}) {
    s.vehicle.yaw_policy = policy;
    s.vehicle.fixed_yaw_rad = 1.25;
    s.vehicle.max_yaw_rate_radps = 0.3;
    const auto samples = urp::sample_reference(s, urp::FlightReference(s, r.plan));
    for (size_t k = 0; k + 1 < samples.size(); ++k) {
      const double dt = samples[k + 1].t_s - samples[k].t_s;
      EXPECT_LE(std::abs(samples[k].yaw_rate_radps), 0.3 + 1e-12);
      EXPECT_NEAR(urp::angle_difference(samples[k].yaw_rad, samples[k + 1].yaw_rad), samples[k].yaw_rate_radps * dt, 1e-9)
          << urp::yaw_policy_name(policy) << " at " << samples[k].t_s;
    }
    if (policy == urp::YawPolicy::kFixed)
      for (const auto& x : samples) EXPECT_DOUBLE_EQ(x.yaw_rad, 1.25);
    if (policy == urp::YawPolicy::kFaceBob) {
      const auto& last = samples.back();
      const double to_bob = std::atan2(s.bob.y() - last.position_m.y(), s.bob.x() - last.position_m.x());
      EXPECT_NEAR(urp::angle_difference(last.yaw_rad, to_bob), 0.0, 1e-6) << "faces Bob by the end";
    }
  }
}

TEST(FlightReference, SlotWindowsAreCentredOnTheSlotsPoints) {
  const urp::Scenario s = load("quadrotor.yaml");
  const urp::SolveResult& r = quadrotor_plan();
  const urp::FlightReference ref(s, r.plan);
  EXPECT_DOUBLE_EQ(ref.slot_window_start_s(0), s.slot_s) << "a fixed start's slot of lead-in";
  EXPECT_DOUBLE_EQ(ref.duration_s(), (r.plan.slots() + 2) * s.slot_s);
  EXPECT_LE((ref.position(0.0).head<2>() - *s.start).norm(), 1e-12);
  EXPECT_LE((ref.position(ref.duration_s()).head<2>() - *s.end).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(ref.position(0.0).z(), s.altitude_m);
}

TEST(AccelFamily, AFixedStartIsLeftAtRestAndAFixedEndReachedAtRest) {
  // The paper plan's first hop commanded 44.7 m/s from hover: under an acceleration limit the
  // first and last moves are now second differences against a held endpoint.
  urp::Scenario s = load("quadrotor.yaml");
  urp::Plan plan = urp::initial_plan(s);  // a straight line at constant speed
  const double first_hop = (plan.position(0) - *s.start).norm() / (s.slot_s * s.slot_s);
  ASSERT_GT(first_hop, *s.max_accel_mps2);
  urp::Evaluation e = urp::evaluate(s, plan);
  EXPECT_GT(e.violations.at("accel"), 1e-3) << "a constant-speed start from rest breaks the limit";
  s.vehicle.start_velocity_mps = (plan.position(1) - plan.position(0)) / s.slot_s;
  s.vehicle.end_at_rest = false;
  e = urp::evaluate(s, plan);
  EXPECT_LE(e.violations.at("accel"), 1e-9) << "the same line, entered and left at its own speed";
}

TEST(AccelFamily, TheRampedLineStartRespectsRestAtBothEnds) {
  const urp::Scenario s = load("quadrotor.yaml");
  const std::optional<urp::Plan> plan = urp::ramped_line_plan(s);
  ASSERT_TRUE(plan.has_value());
  const urp::Evaluation e = urp::evaluate(s, *plan);
  EXPECT_LE(e.violations.at("accel"), 0.0);
  EXPECT_LE(e.violations.at("mobility"), 0.0);
}

TEST(VehicleProfile, YamlKeysAreReadAndValidated) {
  urp::Scenario s = load("quadrotor.yaml", nullptr, {"vehicle.yaw_policy=face_bob", "vehicle.max_yaw_rate_radps=0.5"});
  EXPECT_EQ(s.vehicle.yaw_policy, urp::YawPolicy::kFaceBob);
  EXPECT_EQ(s.vehicle.max_yaw_rate_radps, 0.5);
  auto error_of = [](const std::vector<std::string>& overrides) {
    try {
      load("quadrotor.yaml", nullptr, overrides);
    } catch (const urp::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({"vehicle.yaw_policy=sideways"}).find("vehicle.yaw_policy: must be motion, fixed or face_bob"), std::string::npos)
      << error_of({"vehicle.yaw_policy=sideways"});
  EXPECT_NE(error_of({"vehicle.max_yaw_rate_radps=0"}).find("vehicle.max_yaw_rate_radps"), std::string::npos);
  EXPECT_NE(error_of({"vehicle.setpoint_rate_hz=-1"}).find("vehicle.setpoint_rate_hz"), std::string::npos);
  EXPECT_NE(error_of({"vehicle.start_velocity_mps=[1]"}).find("vehicle.start_velocity_mps"), std::string::npos);
  EXPECT_NE(error_of({"vehicle.wheels=4"}).find("vehicle.wheels: unknown key"), std::string::npos);
  EXPECT_NE(error_of({"vehicle.setpoint_rate_hz=5000"}).find("reference samples"), std::string::npos);
}

TEST(FlightReference, AStartBelowTheAltitudeClimbsFirstWithinTheProfile) {
  // ENDPOINT_CURRENT from a UAV at 20 m used to put point 0 at 100 m with no climb.
  urp::Scenario s = load("quadrotor.yaml", nullptr, {"vehicle.start_altitude_m=20"});
  ASSERT_TRUE(s.vehicle.start_altitude_m);
  const urp::SolveResult& r = quadrotor_plan();
  const urp::FlightReference flat(load("quadrotor.yaml"), r.plan);
  const urp::FlightReference ref(s, r.plan);
  // 80 m at 3 m/s, ramps at 4 m/s^2: 80 / 3 + 3 / 4 s.
  EXPECT_NEAR(ref.climb_s(), 80.0 / 3.0 + 0.75, 1e-12);
  EXPECT_NEAR(ref.duration_s(), flat.duration_s() + ref.climb_s(), 1e-9);
  EXPECT_NEAR(ref.slot_window_start_s(0), flat.slot_window_start_s(0) + ref.climb_s(), 1e-9);
  EXPECT_DOUBLE_EQ(ref.position(0.0).z(), 20.0);
  EXPECT_LE((ref.position(0.0).head<2>() - *s.start).norm(), 1e-12) << "straight up above the start";
  EXPECT_NEAR(ref.position(ref.climb_s()).z(), 100.0, 1e-9);
  double worst_vz = 0.0;
  for (double t = 0.0; t <= ref.climb_s(); t += 0.01) {
    worst_vz = std::max(worst_vz, std::abs(ref.velocity(t).z()));
    EXPECT_LE(std::abs(ref.accel(t).z()), 4.0 + 1e-12);
    EXPECT_LE(ref.velocity(t).head<2>().norm(), 1e-12) << "at rest horizontally while climbing";
    const double h = 1e-6;
    if (t > h && t + h < ref.climb_s())
      EXPECT_NEAR((ref.position(t + h).z() - ref.position(t - h).z()) / (2 * h), ref.velocity(t).z(), 1e-5) << t;
  }
  EXPECT_NEAR(worst_vz, 3.0, 1e-9);
  EXPECT_LE(ref.velocity(ref.climb_s()).norm(), 1e-9) << "the climb ends at rest, where the flight starts";
  for (double t : {0.3, 17.2, 60.0})  // after the climb: the flat reference, later by climb_s
    EXPECT_LE((ref.position(t + ref.climb_s()) - flat.position(t)).norm(), 1e-9);
  urp::Scenario down = load("quadrotor.yaml", nullptr, {"vehicle.start_altitude_m=130"});
  const urp::FlightReference descent(down, r.plan);
  EXPECT_NEAR(descent.position(descent.climb_s() / 2).z(), 115.0, 1e-9) << "a descent is the mirror image";
}
