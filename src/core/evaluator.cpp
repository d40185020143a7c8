#include "uav_relay_planner/evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "uav_relay_planner/channel.h"

namespace uav_relay_planner {

namespace {

double positive_part(double v) { return v > 0.0 ? v : 0.0; }

void check_shape(const Scenario& scenario, const Plan& plan) {
  const size_t n = static_cast<size_t>(scenario.slots());
  auto check = [n](const std::vector<double>& v, const char* name) {
    if (v.size() != n) {
      std::ostringstream os;
      os << "plan." << name << ": must have N = " << n << " entries (got " << v.size() << ")";
      throw InputError(os.str());
    }
    for (double value : v)
      if (!std::isfinite(value)) throw InputError(std::string("plan.") + name + ": must be finite");
  };
  check(plan.x_m, "x_m");
  check(plan.y_m, "y_m");
  check(plan.source_power_w, "source_power_w");
  check(plan.relay_power_w, "relay_power_w");
}

// Worst scaled excess of the cumulative outflow over the relay's cumulative reception.
double causality_violation(const std::vector<double>& rate_relay, const std::vector<double>& rate_out,
                           double scale) {
  double received = 0.0, sent = 0.0, worst = 0.0;
  for (size_t n = 1; n < rate_out.size(); ++n) {
    received += rate_relay[n - 1];
    sent += rate_out[n];
    worst = std::max(worst, sent - received);
  }
  return positive_part(worst) / scale;
}

}  // namespace

double Violations::max() const {
  return std::max({mobility, start, end, source_budget, relay_budget, nonnegativity, causality_bob,
                   causality_eve, no_fly, flight_area});
}

std::string Violations::worst() const {
  const std::pair<const char*, double> families[] = {
      {"mobility", mobility},           {"start", start},
      {"end", end},                     {"source_budget", source_budget},
      {"relay_budget", relay_budget},   {"nonnegativity", nonnegativity},
      {"causality_bob", causality_bob}, {"causality_eve", causality_eve},
      {"no_fly", no_fly},               {"flight_area", flight_area}};
  const auto* best = std::max_element(std::begin(families), std::end(families),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
  return best->first;
}

std::vector<Vec2> flown_path(const Scenario& scenario, const Plan& plan) {
  std::vector<Vec2> path;
  if (scenario.start) path.push_back(*scenario.start);
  for (int n = 0; n < plan.slots(); ++n) path.push_back(plan.position(n));
  if (scenario.end) path.push_back(*scenario.end);
  return path;
}

Evaluation evaluate(const Scenario& scenario, const Plan& plan) {
  check_shape(scenario, plan);
  const int slots = scenario.slots();
  const double g0 = scenario.ref_snr();
  const double step = scenario.step_m();
  const GroundLink alice(scenario.alice, scenario.altitude_m);
  const GroundLink bob(scenario.bob, scenario.altitude_m);

  Evaluation ev;
  ev.rate_relay.assign(slots, 0.0);
  ev.rate_bob.assign(slots, 0.0);
  ev.rate_eve.assign(slots, 0.0);
  ev.rate_eve_each.assign(scenario.eves.size(), std::vector<double>(slots, 0.0));
  // Negative powers are reported as violations; rates use the clipped value so logs stay defined.
  for (int n = 0; n < slots; ++n) {
    const Vec2 q = plan.position(n);
    const double ps = std::max(0.0, plan.source_power_w[n]);
    const double pr = std::max(0.0, plan.relay_power_w[n]);
    ev.rate_relay[n] = link_rate(ps, g0, alice.distance_sq_m2(q));
    ev.rate_bob[n] = link_rate(pr, g0, bob.distance_sq_m2(q));
    double worst_eve = 0.0;
    for (size_t k = 0; k < scenario.eves.size(); ++k) {
      const GroundLink eve(scenario.eves[k], scenario.altitude_m);
      ev.rate_eve_each[k][n] = link_rate(pr, g0, eve.distance_sq_m2(q));
      worst_eve = std::max(worst_eve, ev.rate_eve_each[k][n]);
    }
    ev.rate_eve[n] = worst_eve;
    ev.secrecy_rate_bits_per_hz += ev.rate_bob[n] - worst_eve;
  }
  ev.avg_secrecy_rate_bps_hz = ev.secrecy_rate_bits_per_hz / slots;
  if (scenario.bandwidth_hz)
    ev.secrecy_bits = ev.avg_secrecy_rate_bps_hz * *scenario.bandwidth_hz * scenario.horizon_s;

  Violations& v = ev.violations;
  for (int n = 0; n + 1 < slots; ++n)
    v.mobility = std::max(v.mobility, positive_part((plan.position(n + 1) - plan.position(n)).norm() - step) / step);
  if (scenario.start) v.start = positive_part((plan.position(0) - *scenario.start).norm() - step) / step;
  if (scenario.end) v.end = positive_part((*scenario.end - plan.position(slots - 1)).norm() - step) / step;

  const double ps_budget = scenario.source_budget_w(), pr_budget = scenario.relay_budget_w();
  double ps_sum = 0.0, pr_sum = 0.0, negative = 0.0;
  for (int n = 0; n < slots; ++n) {
    ps_sum += plan.source_power_w[n];
    pr_sum += plan.relay_power_w[n];
    negative = std::max({negative, -plan.source_power_w[n] / ps_budget, -plan.relay_power_w[n] / pr_budget});
  }
  // The source cannot usefully send in the last slot nor the relay in the first: both must be 0.
  negative = std::max({negative, std::abs(plan.source_power_w[slots - 1]) / ps_budget,
                       std::abs(plan.relay_power_w[0]) / pr_budget});
  v.nonnegativity = positive_part(negative);
  v.source_budget = positive_part(ps_sum - slots * ps_budget) / (slots * ps_budget);
  v.relay_budget = positive_part(pr_sum - slots * pr_budget) / (slots * pr_budget);

  double received_total = 0.0;
  for (int n = 0; n + 1 < slots; ++n) received_total += ev.rate_relay[n];
  // Relative to what the relay received, with an absolute floor (evaluator.h): a relay that
  // received almost nothing may forward almost nothing, not a fixed 1e-6 bits/Hz.
  const double scale = std::max(kCausalityScaleFloor_bits_per_hz, received_total);
  v.causality_bob = causality_violation(ev.rate_relay, ev.rate_bob, scale);
  for (const auto& eve_rates : ev.rate_eve_each)
    v.causality_eve = std::max(v.causality_eve, causality_violation(ev.rate_relay, eve_rates, scale));

  if (scenario.has_airspace_limits()) {
    const std::vector<Vec2> path = flown_path(scenario, plan);
    ev.no_fly_violation_m = positive_part(path_incursion_m(scenario.no_fly_zones, scenario.clearance_m, {}, path));
    v.no_fly = ev.no_fly_violation_m / step;
    if (scenario.flight_area) v.flight_area = path_incursion_m({}, 0.0, scenario.flight_area, path) / step;
  }

  ev.max_violation = v.max();
  ev.feasible = ev.max_violation <= kFeasibilityTolerance;
  return ev;
}

}  // namespace uav_relay_planner
