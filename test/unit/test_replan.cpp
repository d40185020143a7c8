// Replanning a mission under way (splice.h, initial_state.h): the carried state starts every
// causality chain, the spliced mission is judged as a whole, and a replan never ends below
// keeping the old plan.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/search/repair.h"

namespace uav_relay_planner {
namespace {

Scenario paper(PlannerOptions& options, const std::vector<std::string>& overrides = {}) {
  Scenario s;
  load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper.yaml", s, options, overrides);
  return s;
}

// Eve moved `distance_m` toward the nearest slot of `plan` from slot `from` on.
Vec3 moved_toward(const Vec3& eve, const Plan& plan, int from, double distance_m) {
  const Vec2 e(eve.x(), eve.y());
  Vec2 nearest = plan.position(from);
  for (int n = from; n < plan.slots(); ++n)
    if ((plan.position(n) - e).norm() < (nearest - e).norm()) nearest = plan.position(n);
  const Vec2 to = e + distance_m * (nearest - e).normalized();
  return Vec3(to.x(), to.y(), eve.z());
}

double sum(const std::vector<double>& v, int from, int to) {
  double s = 0.0;
  for (int n = from; n < to; ++n) s += v[n];
  return s;
}

// The paper mission, flown half way; then Eve moves 300 m toward the rest of the path and the
// rest is replanned. Claims: the new plan starts within one slot's move of the UAV at the splice,
// the whole mission passes the evaluator across the splice (causality chains included), and its
// secrecy against the new Eve is at least that of keeping the old plan.
TEST(Replan, EveMovesTowardTheRemainingPathAtHalfTime) {
  PlannerOptions options;
  Scenario mission = paper(options);
  const SolveResult old = plan_relay(mission, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const int kept = kept_slots_at(mission, 0.5 * mission.horizon_s);
  ASSERT_EQ(kept, mission.slots() / 2);

  const Vec3 eve_before = mission.eves[0];
  mission.eves[0] = moved_toward(eve_before, old.plan, kept, 300.0);
  ASSERT_NEAR((mission.eves[0] - eve_before).norm(), 300.0, 1e-9);
  const ReplanResult r = replan(mission, old.plan, kept, options, PlanMode::kAlternating);
  const Evaluation& whole = r.mission.evaluation;

  const Vec2 splice_position = old.plan.position(kept - 1);
  const double first_move_m = (r.mission.plan.position(kept) - splice_position).norm();
  std::printf("[ replan ] Eve (%.1f, %.1f) -> (%.1f, %.1f); splice after slot %d at (%.1f, %.1f); first move %.3f m "
              "(V = %.1f m)\n"
              "[ replan ] against the new Eve: old plan kept %.6f bps/Hz (%s), replanned %.6f bps/Hz (%s, %s, max "
              "violation %.2e); before the move the old plan had %.6f\n",
              eve_before.x(), eve_before.y(), mission.eves[0].x(), mission.eves[0].y(), kept, splice_position.x(),
              splice_position.y(), first_move_m, mission.step_m(), r.old_plan.avg_secrecy_rate_bps_hz,
              r.old_plan.feasible ? "feasible" : "infeasible", whole.avg_secrecy_rate_bps_hz, r.chosen.c_str(),
              whole.feasible ? "feasible" : "infeasible", whole.max_violation, old.evaluation.avg_secrecy_rate_bps_hz);

  ASSERT_TRUE(r.mission.success()) << r.mission.message;
  for (int n = 0; n < kept; ++n) {
    ASSERT_EQ(r.mission.plan.position(n), old.plan.position(n)) << "flown slot " << n << " changed";
    ASSERT_EQ(r.mission.plan.source_power_w[n], old.plan.source_power_w[n]) << "flown slot " << n;
    ASSERT_EQ(r.mission.plan.relay_power_w[n], old.plan.relay_power_w[n]) << "flown slot " << n;
  }
  EXPECT_LE(first_move_m, mission.step_m() * (1.0 + 1e-6)) << "the new plan jumps away from the UAV";
  EXPECT_TRUE(whole.feasible) << "whole mission violates " << whole.violations.worst() << " by " << whole.max_violation;
  EXPECT_GE(whole.secrecy_rate_bits_per_hz, r.old_plan.secrecy_rate_bits_per_hz - 1e-9)
      << "replanning lost against keeping the old plan";
  // Eve moved toward the path: the old plan is worth less now, and the replan recovers part of it.
  EXPECT_LT(r.old_plan.secrecy_rate_bits_per_hz, old.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_GT(whole.secrecy_rate_bits_per_hz, r.old_plan.secrecy_rate_bits_per_hz + 1e-3) << "the replan changed nothing";
}

// Property over seeded random pictures: holding the old plan as a candidate, a replan never ends
// below keeping it, and the spliced mission is always feasible and continuous at the splice.
TEST(Replan, NeverWorseThanKeepingTheOldPlanOverSeededPictures) {
  PlannerOptions options;
  const Scenario base = paper(options, {"slot_s=2.0"});  // N = 50: quick
  const SolveResult old = plan_relay(base, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int improved = 0;
  for (int trial = 0; trial < 8; ++trial) {
    Scenario mission = base;
    const int kept = 5 + static_cast<int>(35 * u(rng));
    const double angle = 2.0 * M_PI * u(rng), move_m = 100.0 + 400.0 * u(rng);
    mission.eves[0] += Vec3(move_m * std::cos(angle), move_m * std::sin(angle), 0.0);
    if (u(rng) < 0.5) mission.eves.push_back(Vec3(2000.0 * u(rng), 600.0 * u(rng) - 300.0, 0.0));
    const ReplanResult r = replan(mission, old.plan, kept, options, PlanMode::kAlternating);
    ASSERT_TRUE(r.mission.success()) << "trial " << trial << ": " << r.mission.message;
    EXPECT_GE(r.mission.evaluation.secrecy_rate_bits_per_hz, r.old_plan.secrecy_rate_bits_per_hz - 1e-9)
        << "trial " << trial << " (kept " << kept << ")";
    EXPECT_LE((r.mission.plan.position(kept) - old.plan.position(kept - 1)).norm(), mission.step_m() * (1.0 + 1e-6))
        << "trial " << trial;
    if (r.mission.evaluation.secrecy_rate_bits_per_hz > r.old_plan.secrecy_rate_bits_per_hz + 1e-6) ++improved;
  }
  EXPECT_GE(improved, 4) << "replanning hardly ever helped: the candidates are not being planned";
}

// Seen in the demo: the flown slots had spent the source budget to within 1e-8, and the old plan's
// remaining slots, feasible as part of the whole mission, looked infeasible on their own when the
// budget violation was scaled by the few joules left. Scaled by the mission's budget, a kept plan
// that the whole mission accepts is accepted, and a replan does not end below it.
TEST(Replan, ABudgetSpentBeforeTheSpliceStillKeepsTheOldPlan) {
  PlannerOptions options;
  const Scenario mission = paper(options, {"slot_s=2.0"});  // N = 50
  SolveResult old = plan_relay(mission, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const int kept = 30, slots = mission.slots();
  const double budget = slots * mission.source_budget_w();
  for (int n = 0; n < slots; ++n)  // nearly everything before the splice, a hair too much after it
    old.plan.source_power_w[n] = n < kept ? budget * (1.0 - 1e-8) / kept : n + 1 < slots ? budget * 1.5e-8 / (slots - kept - 1) : 0.0;
  scale_relay_power_to_feasible(mission, old.plan);
  const Evaluation whole_old = evaluate(mission, old.plan);
  ASSERT_TRUE(whole_old.feasible) << whole_old.violations.worst() << " " << whole_old.max_violation;
  const Scenario rest = remaining_scenario(mission, old.plan, kept);
  const Evaluation kept_eval = evaluate(rest, slice(old.plan, kept, rest.slots()));
  EXPECT_TRUE(kept_eval.feasible) << kept_eval.violations.worst() << " " << kept_eval.max_violation;
  EXPECT_NEAR(kept_eval.violations.at("source_budget"), whole_old.violations.at("source_budget"), 1e-12);
  const ReplanResult r = replan(mission, old.plan, kept, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.mission.success()) << r.mission.message;
  EXPECT_GE(r.mission.evaluation.secrecy_rate_bits_per_hz, whole_old.secrecy_rate_bits_per_hz - 1e-9) << r.chosen;
}

// The spliced mission judged by one evaluator equals the flown part plus the remaining horizon
// judged from the carried state: the same secrecy sum and the same causality violations.
TEST(Replan, RemainingScenarioAgreesWithTheWholeMission) {
  PlannerOptions options;
  const Scenario mission = paper(options, {"slot_s=1.0"});
  const SolveResult old = plan_relay(mission, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  for (int kept : {1, 30, 61, 98}) {
    const Scenario rest = remaining_scenario(mission, old.plan, kept);
    ASSERT_EQ(rest.slots(), mission.slots() - kept);
    Plan tail = slice(old.plan, kept, rest.slots());
    const Evaluation whole = evaluate(mission, old.plan), part = evaluate(rest, tail);
    EXPECT_NEAR(sum(whole.rate_bob, 0, kept) - sum(whole.rate_eve, 0, kept) + part.secrecy_rate_bits_per_hz,
                whole.secrecy_rate_bits_per_hz, 1e-9)
        << "kept " << kept;
    EXPECT_TRUE(part.feasible) << "kept " << kept << ": " << part.violations.worst() << " " << part.max_violation;
    // Overspend the relay after the splice: both judge the same chains, with the same scale.
    for (double& p : tail.relay_power_w) p *= 4.0;
    const Evaluation whole_over = evaluate(mission, join(old.plan, kept, tail)), part_over = evaluate(rest, tail);
    EXPECT_GT(part_over.violations.at("causality_bob"), 1e-3) << "kept " << kept;
    EXPECT_NEAR(part_over.violations.at("causality_bob"), whole_over.violations.at("causality_bob"), 1e-12) << "kept " << kept;
    EXPECT_NEAR(part_over.violations.at("causality_eve"), whole_over.violations.at("causality_eve"), 1e-12) << "kept " << kept;
  }
}

// A short horizon starting near Bob: whatever the relay carries in, it can forward at once.
Scenario near_bob(double buffer_bits_per_hz, double eve_information_bits_per_hz) {
  Scenario s;
  s.horizon_s = 10.0;
  s.slot_s = 0.5;  // N = 20
  s.start = Vec2(1900.0, 0.0);
  s.end.reset();
  InitialState st;
  st.elapsed_s = 50.0;
  st.relay_received_bits_per_hz = 200.0;
  st.relay_buffer_bits_per_hz = buffer_bits_per_hz;
  st.eve_information_bits_per_hz = {eve_information_bits_per_hz};
  s.initial_state = st;
  return s;
}

// Paper: causality chains start empty. Carried in, a nonzero buffer lets Bob receive from the
// first slot on, and more over the first slots than an empty one allows.
TEST(InitialState, CarriedBufferLetsBobReceiveMoreEarly) {
  PlannerOptions options;
  const SolveResult empty = plan_relay(near_bob(0.0, 0.0), options, PlanMode::kAlternating);
  const SolveResult full = plan_relay(near_bob(40.0, 0.0), options, PlanMode::kAlternating);
  ASSERT_TRUE(empty.success()) << empty.message;
  ASSERT_TRUE(full.success()) << full.message;
  const double early_empty = sum(empty.evaluation.rate_bob, 0, 3), early_full = sum(full.evaluation.rate_bob, 0, 3);
  std::printf("[ state ] Bob over the first 3 slots: %.4f bits/Hz with an empty buffer, %.4f with 40 carried in; "
              "secrecy %.4f -> %.4f bits/Hz\n",
              early_empty, early_full, empty.evaluation.secrecy_rate_bits_per_hz, full.evaluation.secrecy_rate_bits_per_hz);
  EXPECT_LE(empty.evaluation.rate_bob[0], 1e-6) << "Bob received in slot 1 with nothing buffered";
  EXPECT_GT(full.evaluation.rate_bob[0], 0.1) << "the carried buffer was not forwarded in slot 1";
  EXPECT_GT(early_full, early_empty + 0.1);
  EXPECT_GT(full.evaluation.secrecy_rate_bits_per_hz, empty.evaluation.secrecy_rate_bits_per_hz);
}

// What Eve already overheard counts against her chain. With all the relay ever received already
// hers, she may overhear nothing in the first slot: the relay, free to forward Bob's buffer there
// for a fresh Eve, must stay silent, and the plan made for that state does.
TEST(InitialState, EveInformationTightensTheEveChain) {
  PlannerOptions options;
  const Scenario loose = near_bob(40.0, 0.0), tight = near_bob(40.0, 200.0);
  const SolveResult planned_loose = plan_relay(loose, options, PlanMode::kAlternating);
  ASSERT_TRUE(planned_loose.success()) << planned_loose.message;
  const Evaluation loose_plan_tight_state = evaluate(tight, planned_loose.plan);
  const SolveResult planned_tight = plan_relay(tight, options, PlanMode::kAlternating);
  std::printf("[ state ] eve information 0 -> 200 of 200 bits/Hz received: the loose plan's causality_eve %.3g; "
              "relay power in slot 1 %.3g -> %.3g W; secrecy %.4f -> %.4f bits/Hz\n",
              loose_plan_tight_state.violations.at("causality_eve"), planned_loose.plan.relay_power_w[0],
              planned_tight.plan.relay_power_w[0], planned_loose.evaluation.secrecy_rate_bits_per_hz,
              planned_tight.evaluation.secrecy_rate_bits_per_hz);
  ASSERT_GT(planned_loose.plan.relay_power_w[0], 0.0) << "the loose plan does not use slot 1: nothing to tighten";
  EXPECT_GT(loose_plan_tight_state.violations.at("causality_eve"), kFeasibilityTolerance)
      << "Eve's carried information did not tighten her chain";
  ASSERT_TRUE(planned_tight.success()) << planned_tight.message;
  EXPECT_LE(planned_tight.evaluation.violations.at("causality_eve"), kFeasibilityTolerance);
  EXPECT_LE(planned_tight.evaluation.rate_eve[0], 1e-6 * 200.0) << "Eve overheard more than the relay holds";
  EXPECT_LT(planned_tight.evaluation.rate_bob[0], planned_loose.evaluation.rate_bob[0]);
}

// Property over seeded random plans and states: more carried buffer (or less eve information)
// can only help, so no causality violation grows.
TEST(InitialState, MoreHeadroomNeverAddsACausalityViolation) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tightened = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Scenario s = near_bob(0.0, 0.0);
    s.eves = {Vec3(2000 * u(rng), 400 * u(rng) - 200, 0), Vec3(2000 * u(rng), 400 * u(rng) - 200, 0)};
    Plan p = initial_plan(s);
    for (int n = 0; n < p.slots(); ++n) {
      p.set_position(n, *s.start + Vec2(10 * u(rng), 10 * u(rng)));
      p.relay_power_w[n] *= 2.0 * u(rng);
    }
    InitialState& st = *s.initial_state;
    st.relay_received_bits_per_hz = 50.0 * u(rng);
    st.relay_buffer_bits_per_hz = st.relay_received_bits_per_hz * u(rng);
    st.eve_information_bits_per_hz = {st.relay_received_bits_per_hz * u(rng), st.relay_received_bits_per_hz * u(rng)};
    const Evaluation before = evaluate(s, p);
    st.relay_buffer_bits_per_hz += (st.relay_received_bits_per_hz - st.relay_buffer_bits_per_hz) * u(rng);
    for (double& e : st.eve_information_bits_per_hz) e *= u(rng);
    const Evaluation after = evaluate(s, p);
    ASSERT_LE(after.violations.at("causality_bob"), before.violations.at("causality_bob") + 1e-15) << "trial " << trial;
    ASSERT_LE(after.violations.at("causality_eve"), before.violations.at("causality_eve") + 1e-15) << "trial " << trial;
    if (after.violations.at("causality_bob") + after.violations.at("causality_eve") <
        before.violations.at("causality_bob") + before.violations.at("causality_eve"))
      ++tightened;
  }
  EXPECT_GT(tightened, 20) << "the random states hardly ever touched a chain: the property was not exercised";
}

TEST(InitialState, BadStatesAreRefusedNamingTheField) {
  auto refused = [](Scenario s, const std::string& field) {
    try {
      validate(s);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted a bad " << field;
  };
  Scenario s = near_bob(10.0, 5.0);
  EXPECT_NO_THROW(validate(s));
  Scenario free_start = s;
  free_start.start.reset();
  refused(free_start, "start");
  Scenario bad = s;
  bad.initial_state->relay_buffer_bits_per_hz = 300.0;
  refused(bad, "initial_state.relay_buffer_bits_per_hz");
  bad = s;
  bad.initial_state->eve_information_bits_per_hz = {1.0, 2.0};
  refused(bad, "initial_state.eve_information_bits_per_hz");
  bad = s;
  bad.initial_state->eve_information_bits_per_hz = {250.0};
  refused(bad, "initial_state.eve_information_bits_per_hz[0]");
  bad = s;
  bad.initial_state->velocity_mps = Vec2(60.0, 0.0);
  refused(bad, "initial_state.velocity_mps");
  bad = s;
  bad.initial_state->source_energy_j = 1e3;
  refused(bad, "initial_state.source_energy_j");
  bad = s;
  bad.initial_state->elapsed_s = std::nan("");
  refused(bad, "initial_state.elapsed_s");
  PlannerOptions options;
  EXPECT_THROW(plan_relay(s, options, PlanMode::kStatic), InputError);
  const Scenario mission = paper(options, {"slot_s=1.0"});
  for (double at : {0.5, 99.0, -1.0, std::nan("")}) EXPECT_THROW(kept_slots_at(mission, at, "--at"), InputError) << at;
  EXPECT_EQ(kept_slots_at(mission, 1.0), 1);
  EXPECT_EQ(kept_slots_at(mission, 50.999), 50);
}

// A robust replan: the moved Eve is only known to 100 m. The carried eve information is counted at
// the disk's worst case, and the replan ranks by the guaranteed rate, so it guarantees at least
// what keeping the old plan guarantees on the new disk.
TEST(Replan, OnAnUncertainEveItGuaranteesAtLeastKeepingTheOldPlan) {
  PlannerOptions options;
  Scenario mission = paper(options, {"slot_s=1.0"});
  const SolveResult old = plan_relay(mission, options, PlanMode::kAlternating);
  ASSERT_TRUE(old.success()) << old.message;
  const int kept = kept_slots_at(mission, 0.5 * mission.horizon_s);
  mission.eves[0] = moved_toward(mission.eves[0], old.plan, kept, 300.0);
  mission.eve_uncertainty_m = {100.0};
  const ReplanResult r = replan(mission, old.plan, kept, options, PlanMode::kAlternating);
  ASSERT_TRUE(r.mission.success()) << r.mission.message;
  const Evaluation& e = r.mission.evaluation;
  std::printf("[ replan ] eve moved 300 m, r = 100 m: guaranteed %.6f bps/Hz replanned (%s), %.6f keeping the old "
              "plan; nominal %.6f vs %.6f\n",
              e.avg_guaranteed_secrecy_rate_bps_hz, r.chosen.c_str(), r.old_plan.avg_guaranteed_secrecy_rate_bps_hz,
              e.avg_secrecy_rate_bps_hz, r.old_plan.avg_secrecy_rate_bps_hz);
  EXPECT_TRUE(e.feasible) << e.violations.worst();
  EXPECT_GE(e.guaranteed_secrecy_rate_bits_per_hz, r.old_plan.guaranteed_secrecy_rate_bits_per_hz - 1e-9);
  EXPECT_LT(e.avg_guaranteed_secrecy_rate_bps_hz, e.avg_secrecy_rate_bps_hz) << "the disk changes nothing";
}

// With an acceleration limit the first hop of the remaining horizon starts from the UAV's current
// velocity (the point flown one slot before the splice): the paper mission at 2 s slots and
// 5 m/s^2, flown half way, then the UAV is measured (odometry) flying 0.3 rad to the left of the
// plan, 14.9 m/s off its velocity: more than one slot's change (10 m/s) allows, so the old slots
// no longer fit.
struct AccelSplice {
  PlannerOptions options;
  Scenario mission;
  SolveResult old;
  int kept = 0;
  Vec2 velocity_mps;
};

AccelSplice accel_splice() {
  AccelSplice a;
  a.mission = paper(a.options, {"slot_s=2.0", "max_accel_mps2=5"});
  a.old = plan_relay(a.mission, a.options, PlanMode::kAlternating);
  a.kept = a.mission.slots() / 2;
  const Vec2 last_move = a.old.plan.position(a.kept - 1) - a.old.plan.position(a.kept - 2);
  const double turn_rad = 0.3;  // |change| = 2 |v| sin(0.15) = 14.9 m/s at the plan's 50 m/s
  a.velocity_mps = Eigen::Rotation2Dd(turn_rad) * (last_move / a.mission.slot_s);
  return a;
}

// |q[kept] - 2 q[kept-1] + (q[kept-1] - v slot_s)| / slot_s^2: the first hop's acceleration [m/s^2].
double first_hop_accel_mps2(const Scenario& mission, const Plan& whole, int kept, const Vec2& velocity_mps) {
  const Vec2 before = whole.position(kept - 1) - velocity_mps * mission.slot_s;
  return (whole.position(kept) - 2.0 * whole.position(kept - 1) + before).norm() / (mission.slot_s * mission.slot_s);
}

TEST(AccelFirstHop, TheEvaluatorCountsTheCurrentVelocity) {
  const AccelSplice a = accel_splice();
  ASSERT_TRUE(a.old.success()) << a.old.message;
  const Scenario rest = remaining_scenario(a.mission, a.old.plan, a.kept, a.velocity_mps);
  const Plan old_rest = slice(a.old.plan, a.kept, rest.slots());
  const Evaluation e = evaluate(rest, old_rest);
  const double hop = first_hop_accel_mps2(a.mission, a.old.plan, a.kept, a.velocity_mps);
  std::printf("[ accel ] the old plan's first hop against the measured velocity: %.3f m/s^2 (limit 5); "
              "evaluator worst_accel %.3f m/s^2, violation %.3g\n",
              hop, e.measures[family_index("accel")], e.violations[family_index("accel")]);
  ASSERT_GT(hop, 5.0) << "the picture does not test the first hop";
  EXPECT_NEAR(e.measures[family_index("accel")], hop, 1e-9) << "the evaluator ignores the current velocity";
  EXPECT_FALSE(e.feasible);
  // The kept slots' own last move as the velocity: the old plan fits as it did in the whole mission.
  EXPECT_TRUE(evaluate(remaining_scenario(a.mission, a.old.plan, a.kept), old_rest).feasible);
}

TEST(AccelFirstHop, AReplanRespectsTheCurrentVelocity) {
  const AccelSplice a = accel_splice();
  ASSERT_TRUE(a.old.success()) << a.old.message;
  const ReplanResult r = replan(a.mission, a.old.plan, a.kept, a.options, PlanMode::kAlternating, {}, a.velocity_mps);
  ASSERT_TRUE(r.mission.success()) << r.mission.message;
  const double hop = first_hop_accel_mps2(a.mission, r.mission.plan, a.kept, a.velocity_mps);
  const Evaluation rest = evaluate(remaining_scenario(a.mission, a.old.plan, a.kept, a.velocity_mps),
                                   slice(r.mission.plan, a.kept, a.mission.slots() - a.kept));
  std::printf("[ accel ] replanned (%s) from the measured velocity: first hop %.4f m/s^2 (limit 5), remaining "
              "horizon %s (max violation %.2e), whole mission %.6f bps/Hz\n",
              r.chosen.c_str(), hop, rest.feasible ? "feasible" : "infeasible", rest.max_violation,
              r.mission.evaluation.avg_secrecy_rate_bps_hz);
  EXPECT_LE(hop, 5.0 * (1.0 + 1e-5)) << "the first hop ignores the current velocity";
  EXPECT_TRUE(rest.feasible) << rest.violations.worst();
  EXPECT_TRUE(r.mission.evaluation.feasible) << r.mission.evaluation.violations.worst();
}

// The braking start flies a carried velocity the straight line cannot: the UAV at the splice
// moving away from Bob at 40 m/s, under 5 m/s^2. (With a measured velocity as far from the
// kept slots' as this, no first hop fits both, and there is no braking start.)
TEST(AccelFirstHop, TheBrakingStartFliesTheCarriedVelocity) {
  const AccelSplice a = accel_splice();
  ASSERT_TRUE(a.old.success()) << a.old.message;
  const Vec2 last_move = a.old.plan.position(a.kept - 1) - a.old.plan.position(a.kept - 2);
  Scenario rest = remaining_scenario(a.mission, a.old.plan, a.kept);
  rest.initial_state->velocity_mps = -40.0 * last_move.normalized();
  const Evaluation line = evaluate(rest, initial_plan(rest));
  const std::optional<Plan> braking = braking_start_plan(rest);
  ASSERT_TRUE(braking);
  const Evaluation e = evaluate(rest, *braking);
  std::printf("[ accel ] braking start from 40 m/s away from Bob: worst accel %.4f m/s^2 (straight line %.3f), "
              "mobility %.2g, max violation %.2g\n",
              e.measures[family_index("accel")], line.measures[family_index("accel")],
              e.violations[family_index("mobility")], e.max_violation);
  EXPECT_GT(line.violations[family_index("accel")], 0.0) << "the straight line fits: the picture tests nothing";
  EXPECT_LE(e.violations[family_index("accel")], 1e-12);
  EXPECT_LE(e.violations[family_index("mobility")], 1e-12);
  EXPECT_TRUE(e.feasible) << e.violations.worst();
  EXPECT_FALSE(braking_start_plan(remaining_scenario(a.mission, a.old.plan, a.kept, rest.initial_state->velocity_mps)));
}

// relay_plan --resume reads the old plan back from its plan.csv: every digit survives, and a file
// that is not one, or was made with another slot_s, is refused naming the file and the line.
TEST(PlanCsv, RoundTripsAndRefusesBadFilesNamingTheLine) {
  PlannerOptions options;
  const Scenario s = paper(options, {"slot_s=4.0"});
  SolveResult r;
  r.plan = initial_plan(s);
  r.plan.x_m[3] = 1.0 / 3.0;
  r.evaluation = evaluate(s, r.plan);
  const std::string text = format_plan_csv(s, r);
  const Plan back = parse_plan_csv(text, "plan.csv", s.slot_s);
  EXPECT_EQ(back.x_m, r.plan.x_m);
  EXPECT_EQ(back.y_m, r.plan.y_m);
  EXPECT_EQ(back.source_power_w, r.plan.source_power_w);
  EXPECT_EQ(back.relay_power_w, r.plan.relay_power_w);
  auto refused = [&](const std::string& bad, double slot_s, const std::string& says) {
    try {
      parse_plan_csv(bad, "plan.csv", slot_s);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("plan.csv", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << says;
  };
  refused(text, 2.0, "line 2, t_s: 2 is not slot 1's midpoint 1 for slot_s 2 (the plan was made with another slot_s)");
  refused("n,t_s,x\n", s.slot_s, "header lacks the column x_m");
  std::string nan_row = text;  // slot 1's x_m (third field) -> nan
  const size_t x_at = nan_row.find(',', nan_row.find(',', nan_row.find('\n') + 1) + 1) + 1;
  nan_row.replace(x_at, nan_row.find(',', x_at) - x_at, "nan");
  refused(nan_row, s.slot_s, "line 2, x_m: must be a finite number");
  refused(text.substr(0, text.find('\n') + 1), s.slot_s, "no slot rows");
  EXPECT_THROW(read_plan_csv_file("/nonexistent/plan.csv", s.slot_s), InputError);
}

}  // namespace
}  // namespace uav_relay_planner
