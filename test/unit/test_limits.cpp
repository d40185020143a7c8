// Issue 14 items 5 and 6: the bounded input range, checked derived counts, tiny numbers.
// Scenarios from the adversarial run; each claim is one the old code broke.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/starts/initial_path.h"
#include "uav_relay_planner/model/limits.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/io/scenario_io.h"

namespace urp = uav_relay_planner;

namespace {

const std::string kScene = "alice: [0, 0, 0]\nbob: [2000, 0, 0]\neves: [[1000, 100, 0]]\n";

// The InputError message of loading kScene + yaml and planning it in `mode` ("" = accepted).
std::string plan_error(const std::string& yaml, urp::PlanMode mode = urp::PlanMode::kAlternating) {
  urp::Scenario s;
  urp::PlannerOptions o;
  try {
    urp::load_scenario_string(kScene + yaml, s, o);
    o.max_outer_iterations = 1;
    urp::plan_relay(s, o, mode);
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

// `--set 'alice=[1e200,0,0]' --set start=null --set end=null` used to end in "cannot create
// std::vector larger than max_size()" (CLI exit 3, service "internal error").
TEST(Limits, HugeFiniteCoordinatesAndLengthsAreInputErrorsNamingTheField) {
  const std::pair<std::string, std::string> cases[] = {
      {"alice: [1e200, 0, 0]\n", "alice: every coordinate must be a finite number in [-1000000, 1000000] m"},
      {"eves: [[0, -1.5e6, 0]]\n", "eves[0]: every coordinate"},
      {"bob: [2000, 0, -1e300]\n", "bob: every coordinate"},
      {"start: [1e7, 0]\n", "start: every coordinate"},
      {"altitude_m: 1e7\n", "altitude_m: must be at most 1000000 m"},
      {"horizon_s: 1e300\nslot_s: 1e296\n", "horizon_s: must be at most"},
      {"max_speed_mps: 1e300\n", "max_speed_mps: must be at most"},
      {"clearance_m: 1e300\n", "clearance_m: must be a finite number in [0, 1000000]"},
      {"no_fly_zones: [{center: [1e200, 0], radius_m: 5}]\n", "no_fly_zones[0].center: every coordinate"},
      {"no_fly_zones: [{center: [5000, 0], radius_m: 1e300}]\n", "no_fly_zones[0].radius_m: must be a finite number in (0, 1000000]"},
      {"no_fly_zones: [{vertices: [[0, 0], [1e300, 0], [0, 1e300]]}]\n", "no_fly_zones[0].vertices[1]: every coordinate"},
      {"flight_area: {min_x: -1e300, max_x: 1, min_y: 0, max_y: 1}\n", "flight_area: every bound"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string key = yaml.substr(0, yaml.find(':'));
    std::string doc = yaml;
    for (const std::string node : {"alice", "bob", "eves"}) {
      if (node == key) continue;  // the case's own value replaces the scene's
      const size_t at = kScene.find(node + ":");
      doc += kScene.substr(at, kScene.find('\n', at) - at + 1);
    }
    if (key == "alice" || key == "bob" || key == "eves") doc += "start: null\nend: null\n";  // as in the report
    urp::Scenario s;
    urp::PlannerOptions o;
    std::string msg;
    try {
      urp::load_scenario_string(doc, s, o);
    } catch (const urp::InputError& e) {
      msg = e.what();
    }
    EXPECT_EQ(msg.rfind(expected, 0), 0u) << yaml << " -> " << (msg.empty() ? "accepted" : msg);
  }
}

// A validated scenario at the corners of the range still gives finite rates: the largest power
// and reference SNR at the minimum clearance, and the farthest nodes.
TEST(Limits, TheCornersOfTheRangeGiveFiniteRates) {
  urp::Scenario s;
  s.alice = urp::Vec3(-urp::kMaxCoordinate_m, urp::kMaxCoordinate_m, 0.0);
  s.bob = urp::Vec3(urp::kMaxCoordinate_m, -urp::kMaxCoordinate_m, 0.0);
  s.eves = {urp::Vec3(0.0, 0.0, 0.0)};
  s.altitude_m = urp::kMinAltitudeClearance_m;
  s.source_power_dbm = s.relay_power_dbm = 60.0;
  s.ref_snr_db = 200.0;
  s.start.reset();
  s.end.reset();
  ASSERT_NO_THROW(urp::validate(s));
  urp::Plan p = urp::hover_plan(s.slots(), urp::Vec2(s.alice.x(), s.alice.y()));
  p.source_power_w.assign(s.slots(), s.source_budget_w());
  p.relay_power_w.assign(s.slots(), s.relay_budget_w());
  p.set_position(1, urp::Vec2(0.0, 0.0));  // right above the eve
  const urp::Evaluation e = urp::evaluate(s, p);
  for (int n = 0; n < s.slots(); ++n) {
    EXPECT_TRUE(std::isfinite(e.rate_relay[n]) && std::isfinite(e.rate_bob[n]) && std::isfinite(e.rate_eve[n]))
        << "slot " << n << ": " << e.rate_relay[n] << " " << e.rate_bob[n] << " " << e.rate_eve[n];
  }
  EXPECT_TRUE(std::isfinite(e.secrecy_rate_bits_per_hz));
  EXPECT_TRUE(std::isfinite(e.max_violation));
}

// `altitude_m: 1e-300` gave a success with rate_relay = inf.
TEST(Limits, TheUavFliesAtLeastOneMetreAboveEveryGroundNode) {
  EXPECT_EQ(plan_error("altitude_m: 1e-300\n").rfind("altitude_m: must be at least 1 m above every ground node", 0), 0u)
      << plan_error("altitude_m: 1e-300\n");
  urp::Scenario s;
  s.eves = {urp::Vec3(1000, 100, 99.5)};
  try {
    urp::validate(s);
    ADD_FAILURE() << "an eve 0.5 m below the UAV was accepted";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("eves[0] z = 99.5"), std::string::npos) << e.what();
  }
  s.eves = {urp::Vec3(1000, 100, 99.0)};  // exactly the minimum clearance
  EXPECT_NO_THROW(urp::validate(s));
}

TEST(Limits, DerivedCountsAreCheckedNotCast) {
  EXPECT_EQ(urp::checked_count(std::nan(""), 10), -1);
  EXPECT_EQ(urp::checked_count(1e300, 10), -1);
  EXPECT_EQ(urp::checked_count(-1.0, 10), -1);
  EXPECT_EQ(urp::checked_count(std::numeric_limits<double>::infinity(), 10), -1);
  EXPECT_EQ(urp::checked_count(7.0, 10), 7);
  // A path far longer than the horizon can fly, with a minute step: int(ceil(1e303)) was
  // undefined behaviour (in practice INT_MIN, clamped to one move per edge: a plan that flew
  // 1 km in one slot).
  urp::Scenario s;
  s.max_speed_mps = 1e-300;
  s.start.reset();
  s.end.reset();
  ASSERT_NO_THROW(urp::validate(s));
  EXPECT_FALSE(urp::path_plan(s, {urp::Vec2(0, 0), urp::Vec2(1000, 0)}).has_value());
}

// log2(1 + x) rounds x < 1.1e-16 to a rate of exactly 0.
TEST(TinyNumbers, RatesUseLog1p) {
  EXPECT_DOUBLE_EQ(urp::rate_bps_hz(1e-20), 1e-20 / std::log(2.0));
  EXPECT_DOUBLE_EQ(urp::rate_bps_hz(1.0), 1.0);
  EXPECT_GT(urp::link_rate(1e-13, 1.0, 1e4), 0.0) << "-100 dBm over 100 m at a 0 dB reference SNR";
}

// The relay received (almost) nothing but forwards 1e-9 bits/Hz: with causality scaled by
// max(1, received) that passed as feasible (1e-9 < 1e-6). It is 1000 times the floor now.
TEST(TinyNumbers, ARelayThatReceivedNothingCannotForward) {
  urp::Scenario s;
  s.horizon_s = 3;
  s.slot_s = 1;
  s.start.reset();
  s.end.reset();
  urp::Plan p = urp::hover_plan(3, urp::Vec2(1000, -100));
  p.source_power_w = {0, 0, 0};
  // Bob's rate ~1e-9 bits/Hz in slot 2: pr g0 / d^2 = 1e-9 ln 2.
  const double d2 = urp::GroundLink(s.bob, s.altitude_m).distance_sq_m2(p.position(1));
  p.relay_power_w = {0, 1e-9 * std::log(2.0) * d2 / s.ref_snr(), 0};
  const urp::Evaluation e = urp::evaluate(s, p);
  ASSERT_NEAR(e.rate_bob[1], 1e-9, 1e-12);
  EXPECT_FALSE(e.feasible) << "forwarded " << sum(e.rate_bob) << " bits/Hz of " << sum(e.rate_relay) << " received";
  EXPECT_GT(e.violations.at("causality_bob"), 100 * urp::kFeasibilityTolerance);
}

// The adversarial scenario: slot_s 5, source -100 dBm, relay 60 dBm, ref_snr 0 dB. ferry used to
// send 3e6 times what the relay received. Whatever a mode returns as a success, Bob (and so the
// secrecy) gets at most what the relay received plus the 1e-12 bits/Hz floor.
TEST(TinyNumbers, SecrecyNeverExceedsWhatTheRelayReceived) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string(kScene + "slot_s: 5\nsource_power_dbm: -100\nrelay_power_dbm: 60\nref_snr_db: 0\n", s, o);
  for (const urp::PlanMode mode : {urp::PlanMode::kFerry, urp::PlanMode::kStatic, urp::PlanMode::kAlternating}) {
    const urp::SolveResult r = urp::plan_relay(s, o, mode);
    if (!r.success()) continue;
    const urp::Evaluation& e = r.evaluation;
    double received = 0.0, forwarded = 0.0;
    for (int n = 0; n + 1 < s.slots(); ++n) received += e.rate_relay[n];
    for (int n = 1; n < s.slots(); ++n) forwarded += e.rate_bob[n];
    EXPECT_LE(forwarded, received + 1e-12) << urp::to_string(mode) << ": received " << received;
    EXPECT_LE(e.secrecy_rate_bits_per_hz, received + 1e-12) << urp::to_string(mode);
  }
}
