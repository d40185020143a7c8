// Data ferrying's timeline and starting plan (the paper's reference [WZMA], Sec. V-B benchmark):
// hover above Alice receiving, fly straight to Bob without sending or receiving, hover above Bob
// transmitting; the split of hover time maximises the closed-form ferry rate (baseline_plans.h).
#include <algorithm>
#include <climits>
#include <cmath>
#include <utility>
#include <vector>

#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/model/limits.h"
#include "uav_relay_planner/starts/speed_profile.h"
#include "uav_relay_planner/starts/keep_moving.h"

namespace uav_relay_planner {

namespace {

Vec2 ground_xy(const Vec3& p) { return Vec2(p.x(), p.y()); }

double unit_snr(const Scenario& s, const Vec3& node, const Vec2& q, double budget_w) {
  return budget_w * s.ref_snr() / GroundLink(node, s.altitude_m).distance_sq_m2(q);
}

// With an acceleration limit A the trip cannot jump from hover to Vmax: its move lengths ramp up
// by at most a = A slot_s^2 per move from 0 (hover), cruise at no more than V, and ramp down to 0
// (speed_profile.h, both ends at hover) for the fewest moves that cover the distance, scaled down
// to it exactly (which keeps every bound). So every second difference of the flown path, hover
// points included, is at most a. Empty without a limit or for no distance; more than N + 1 moves
// when the trip cannot fit the horizon.
std::vector<double> ramped_moves_m(const Scenario& s) {
  const double distance = (ground_xy(s.bob) - ground_xy(s.alice)).norm();
  if (!s.max_accel_mps2 || !(distance > 0.0)) return {};
  const double a = *s.max_accel_mps2 * s.slot_s * s.slot_s, v = s.step_m();
  const int cap = s.slots() + 1;
  const int moves = fewest_ramped_moves(distance, a, v, RampEnds{}, cap);
  if (moves < 0) return std::vector<double>(cap + 1, 0.0);  // does not fit: longer than any timeline
  return ramped_moves_m(distance, moves, a, v, RampEnds{});
}

}  // namespace

int ferry_trip_moves(const Scenario& s) {
  if (s.max_accel_mps2) return static_cast<int>(ramped_moves_m(s).size());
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
  if (!t.fits()) return keep_moving(s, std::move(plan));
  const int arrive = t.first_transmit_slot();
  if (s.max_accel_mps2) {  // the ramped trip (ramped_moves_m)
    const std::vector<double> d = ramped_moves_m(s);
    const Vec2 direction = d.empty() ? Vec2(0.0, 0.0) : Vec2((bob - alice).normalized());
    double flown = 0.0;
    for (int n = t.receive_slots; n < t.slots; ++n) {
      const size_t k = n - t.receive_slots;  // the move into slot n
      if (n >= arrive || k >= d.size()) {
        plan.set_position(n, bob);
      } else {
        flown += d[k];
        plan.set_position(n, alice + flown * direction);
      }
    }
  }
  for (int n = t.receive_slots; n < t.slots && !s.max_accel_mps2; ++n) {
    const int moves = n - (t.receive_slots - 1);  // moves made since leaving Alice
    plan.set_position(n, n >= arrive || t.trip_moves == 0
                             ? bob
                             : Vec2(alice + (bob - alice) * (double(moves) / t.trip_moves)));
  }
  for (int n = 0; n < t.receive_slots; ++n) plan.source_power_w[n] = s.source_budget_w() * t.slots / t.receive_slots;
  for (int n = arrive; n < t.slots; ++n) plan.relay_power_w[n] = s.relay_budget_w() * t.slots / t.transmit_slots;
  return keep_moving(s, std::move(plan));  // a fixed wing loiters at the hover points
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

}  // namespace uav_relay_planner
