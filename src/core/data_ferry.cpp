// Data ferrying (the paper's reference [WZMA], Sec. V-B benchmark): hover above Alice receiving,
// fly straight to Bob at Vmax without sending or receiving, hover above Bob transmitting. The split
// of hover time maximises the closed-form ferry rate (baselines.h); the powers come from the DC
// power stage with the ferry's slot mask.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "uav_relay_planner/baselines.h"
#include "uav_relay_planner/channel.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/format.h"
#include "uav_relay_planner/limits.h"
#include "uav_relay_planner/plan_search.h"

namespace uav_relay_planner {

namespace {

Vec2 ground_xy(const Vec3& p) { return Vec2(p.x(), p.y()); }

double unit_snr(const Scenario& s, const Vec3& node, const Vec2& q, double budget_w) {
  return budget_w * s.ref_snr() / GroundLink(node, s.altitude_m).distance_sq_m2(q);
}

}  // namespace

int ferry_trip_moves(const Scenario& s) {
  const double distance = (ground_xy(s.bob) - ground_xy(s.alice)).norm();
  const double moves = std::ceil(distance / s.step_m() - 1e-9);  // an exact multiple needs no extra move
  if (moves <= 0.0) return 0;
  const int count = checked_count(moves, INT_MAX / 2);
  return count < 0 ? INT_MAX / 2 : count;  // saturate: such a trip never fits the horizon
}

int ferry_max_receive_slots(const Scenario& s) {
  return s.slots() - std::max(ferry_trip_moves(s) - 1, 0) - 1;
}

FerryTimeline ferry_timeline(const Scenario& s, int receive_slots) {
  FerryTimeline t;
  t.slots = s.slots();
  t.trip_moves = ferry_trip_moves(s);
  t.transit_slots = std::max(t.trip_moves - 1, 0);
  t.receive_slots = receive_slots;
  t.transmit_slots = t.slots - receive_slots - t.transit_slots;
  return t;
}

double ferry_secrecy_rate(const Scenario& s, const FerryTimeline& t) {
  if (!t.fits()) return 0.0;
  const Vec2 above_alice = ground_xy(s.alice), above_bob = ground_xy(s.bob);
  const double a = unit_snr(s, s.alice, above_alice, s.source_budget_w());
  const double b = unit_snr(s, s.bob, above_bob, s.relay_budget_w());
  double e = 0.0;
  for (const Vec3& eve : s.eves) e = std::max(e, unit_snr(s, eve, above_bob, s.relay_budget_w()));
  const double n = t.slots, n1 = t.receive_slots, n2 = t.transmit_slots;
  const double received = n1 * rate_bps_hz(a * n / n1);  // whole source budget over n1 slots
  const double x = std::min(rate_bps_hz(b * n / n2), received / n2);
  return n2 * detail::slot_secrecy(x, b, e) / n;
}

FerryTimeline best_ferry_timeline(const Scenario& s) {
  const int last = ferry_max_receive_slots(s);
  if (last < 1) return ferry_timeline(s, 0);  // does not fit
  FerryTimeline best = ferry_timeline(s, 1);
  double best_rate = ferry_secrecy_rate(s, best);
  for (int n1 = 2; n1 <= last; ++n1) {
    const FerryTimeline t = ferry_timeline(s, n1);
    const double rate = ferry_secrecy_rate(s, t);
    if (rate > best_rate) {
      best = t;
      best_rate = rate;
    }
  }
  return best;
}

Plan ferry_initial_plan(const Scenario& s, const FerryTimeline& t) {
  const Vec2 alice = ground_xy(s.alice), bob = ground_xy(s.bob);
  Plan plan = hover_plan(s.slots(), alice);
  if (!t.fits()) return plan;
  const int arrive = t.first_transmit_slot();
  for (int n = t.receive_slots; n < t.slots; ++n) {
    const int moves = n - (t.receive_slots - 1);  // moves made since leaving Alice
    plan.set_position(n, n >= arrive || t.trip_moves == 0
                             ? bob
                             : Vec2(alice + (bob - alice) * (double(moves) / t.trip_moves)));
  }
  for (int n = 0; n < t.receive_slots; ++n) plan.source_power_w[n] = s.source_budget_w() * t.slots / t.receive_slots;
  for (int n = arrive; n < t.slots; ++n) plan.relay_power_w[n] = s.relay_budget_w() * t.slots / t.transmit_slots;
  return plan;
}

PowerMask ferry_power_mask(const FerryTimeline& t) {
  PowerMask mask;
  mask.source_may_send.assign(t.slots, false);
  mask.relay_may_send.assign(t.slots, false);
  for (int n = 0; n < t.slots; ++n) {
    mask.source_may_send[n] = n < t.receive_slots;
    mask.relay_may_send[n] = t.fits() && n >= t.first_transmit_slot();
  }
  return mask;
}

SolveResult plan_ferry(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress) {
  // Data ferrying ignores the scenario's start and end points, as in the paper: it always starts
  // above Alice and ends above Bob, and is planned and evaluated on a copy with free endpoints.
  const Scenario free_scenario = free_endpoints(scenario);
  validate(free_scenario);
  validate(options);
  const FerryTimeline t = best_ferry_timeline(free_scenario);
  const Plan initial = ferry_initial_plan(free_scenario, t);
  if (free_scenario.has_airspace_limits()) {
    // The baseline's route is fixed (hover over Alice, straight to Bob): no-fly zones on it or a
    // flight area that excludes it make the baseline undefined, which is said, not hidden.
    const Evaluation ev = evaluate(free_scenario, initial);
    if (ev.violations.no_fly > 0.0 || ev.violations.flight_area > 0.0) {
      SolveResult r;
      r.status = SolveStatus::kInfeasible;
      r.message = "data ferrying: the fixed route (hover above Alice, straight to Bob, hover above Bob) " +
                  std::string(ev.violations.no_fly > 0.0 ? "enters a no-fly zone" : "leaves flight_area") +
                  " (by " + format_number(ev.violations.no_fly > 0.0 ? ev.no_fly_violation_m
                                                                     : ev.violations.flight_area * free_scenario.step_m()) +
                  " m); the ferry baseline needs that route clear";
      return r;
    }
  }
  char what[320];
  if (!t.fits()) {
    // Not an error: the best ferrying plan is to send nothing (rate 0, feasible).
    const Scenario& s = free_scenario;
    const double distance = (ground_xy(s.bob) - ground_xy(s.alice)).norm();
    std::snprintf(what, sizeof what,
                  "horizon too short for data ferrying: trip needs %g s (%g m at %g m/s) plus a slot "
                  "hovering above Alice and one above Bob (%d slots of %g s), horizon is %g s (%d slots); "
                  "zero-power plan",
                  distance / s.max_speed_mps, distance, s.max_speed_mps, t.transit_slots + 2, s.slot_s, s.horizon_s,
                  s.slots());
    PlanSearch search(free_scenario, options, progress);
    search.start(initial);
    return search.finish(SolveStatus::kConverged, what);
  }
  std::snprintf(what, sizeof what,
                "data ferrying: receive %d slots above Alice, fly %d slots, transmit %d slots above Bob, "
                "closed-form rate %.6g bits/s/Hz",
                t.receive_slots, t.transit_slots, t.transmit_slots, ferry_secrecy_rate(free_scenario, t));
  return detail::run_power_stage(free_scenario, options, progress, initial, ferry_power_mask(t), what);
}

}  // namespace uav_relay_planner
