#include "uav_relay_planner/evaluator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/model/propulsion.h"

namespace uav_relay_planner {

namespace {

void check_shape(const Scenario& scenario, const Plan& plan) {
  const size_t n = static_cast<size_t>(scenario.slots());
  auto check = [n](const std::vector<double>& v, const char* name) {
    if (v.size() != n) {
      std::ostringstream os;
      os << "must have N = " << n << " entries (got " << v.size() << ")";
      throw InputError(std::string("plan.") + name, os.str());
    }
  };
  check(plan.x_m, "x_m");
  check(plan.y_m, "y_m");
  check(plan.source_power_w, "source_power_w");
  check(plan.relay_power_w, "relay_power_w");
}

// The first non-finite value of a plan of the right shape, as "plan.<field>[<slot index>]"; empty
// when every value is finite.
std::string first_non_finite(const Plan& plan) {
  const std::pair<const std::vector<double>*, const char*> fields[] = {
      {&plan.x_m, "x_m"}, {&plan.y_m, "y_m"}, {&plan.source_power_w, "source_power_w"}, {&plan.relay_power_w, "relay_power_w"}};
  for (const auto& [values, name] : fields)
    for (size_t n = 0; n < values->size(); ++n)
      if (!std::isfinite((*values)[n])) return std::string("plan.") + name + "[" + std::to_string(n) + "]";
  return "";
}

// A plan with a non-finite value (a failed solve's NaN) judged without computing anything from
// it: infeasible, rates 0, and the field named.
Evaluation non_finite_evaluation(const Scenario& scenario, std::string field) {
  const size_t slots = static_cast<size_t>(scenario.slots()), eves = scenario.eves.size();
  Evaluation ev;
  ev.rate_relay.assign(slots, 0.0);
  ev.rate_bob.assign(slots, 0.0);
  ev.rate_eve.assign(slots, 0.0);
  ev.rate_eve_each.assign(eves, std::vector<double>(slots, 0.0));
  ev.rate_eve_guaranteed.assign(slots, 0.0);
  ev.rate_eve_guaranteed_each.assign(eves, std::vector<double>(slots, 0.0));
  ev.measures.assign(families().size(), 0.0);
  ev.max_violation = std::numeric_limits<double>::infinity();
  ev.feasible = false;
  ev.non_finite = std::move(field);
  ev.propulsion_energy_j = ev.mean_propulsion_power_w = ev.peak_propulsion_power_w = std::numeric_limits<double>::quiet_NaN();
  ev.secrecy_bits_per_hz_per_joule = ev.guaranteed_secrecy_bits_per_hz_per_joule = std::numeric_limits<double>::quiet_NaN();
  ev.propulsion_note = "not computed: " + ev.non_finite + " is not finite";
  return ev;
}

}  // namespace

Violations::Violations() : scaled_(families().size(), 0.0) {}

double Violations::at(const std::string& family) const {
  const int i = family_index(family);
  if (i < 0) throw std::out_of_range("no constraint family named '" + family + "'");
  return scaled_[i];
}

double Violations::max() const { return scaled_.empty() ? 0.0 : *std::max_element(scaled_.begin(), scaled_.end()); }

std::string Violations::worst() const {
  const auto best = std::max_element(scaled_.begin(), scaled_.end());
  return families()[best - scaled_.begin()]->name();
}

void validate(const Scenario& scenario, const Plan& plan) {
  check_shape(scenario, plan);
  const std::string field = first_non_finite(plan);
  if (!field.empty()) throw InputError(field, "must be finite");
}

std::string Evaluation::infeasibility() const {
  if (!non_finite.empty()) return non_finite + " is not finite";
  return violations.worst();
}

std::vector<Vec2> flown_path(const Scenario& scenario, const Plan& plan) {
  std::vector<Vec2> path;
  if (scenario.start) path.push_back(*scenario.start);
  for (int n = 0; n < plan.slots(); ++n) path.push_back(plan.position(n));
  if (scenario.end) path.push_back(*scenario.end);
  return path;
}

double secrecy_rate_at(const Scenario& scenario, const Plan& plan, const std::vector<Vec3>& eve_positions) {
  const double g0 = scenario.ref_snr();
  const GroundLink bob(scenario.bob, scenario.altitude_m);
  std::vector<GroundLink> eves;
  for (const Vec3& e : eve_positions) eves.emplace_back(e, scenario.altitude_m);
  double total = 0.0;
  for (int n = 0; n < plan.slots(); ++n) {
    const Vec2 q = plan.position(n);
    const double pr = std::max(0.0, plan.relay_power_w[n]);
    double worst_eve = 0.0;
    for (const GroundLink& eve : eves) worst_eve = std::max(worst_eve, link_rate(pr, g0, eve.distance_sq_m2(q)));
    total += link_rate(pr, g0, bob.distance_sq_m2(q)) - worst_eve;
  }
  return total;
}

Evaluation evaluate(const Scenario& scenario, const Plan& plan) {
  check_shape(scenario, plan);
  if (std::string field = first_non_finite(plan); !field.empty()) return non_finite_evaluation(scenario, std::move(field));
  const int slots = scenario.slots();
  const double g0 = scenario.ref_snr();
  const GroundLink alice(scenario.alice, scenario.altitude_m);
  const GroundLink bob(scenario.bob, scenario.altitude_m);

  Evaluation ev;
  ev.rate_relay.assign(slots, 0.0);
  ev.rate_bob.assign(slots, 0.0);
  ev.rate_eve.assign(slots, 0.0);
  ev.rate_eve_each.assign(scenario.eves.size(), std::vector<double>(slots, 0.0));
  ev.rate_eve_guaranteed.assign(slots, 0.0);
  ev.rate_eve_guaranteed_each.assign(scenario.eves.size(), std::vector<double>(slots, 0.0));
  std::vector<EveDisk> disks;
  for (size_t k = 0; k < scenario.eves.size(); ++k) disks.emplace_back(scenario, k);
  // Negative powers are reported as violations; rates use the clipped value so logs stay defined.
  for (int n = 0; n < slots; ++n) {
    const Vec2 q = plan.position(n);
    const double ps = std::max(0.0, plan.source_power_w[n]);
    const double pr = std::max(0.0, plan.relay_power_w[n]);
    ev.rate_relay[n] = link_rate(ps, g0, alice.distance_sq_m2(q));
    ev.rate_bob[n] = link_rate(pr, g0, bob.distance_sq_m2(q));
    double worst_eve = 0.0, guaranteed_eve = 0.0;
    for (size_t k = 0; k < scenario.eves.size(); ++k) {
      const GroundLink eve(scenario.eves[k], scenario.altitude_m);
      ev.rate_eve_each[k][n] = link_rate(pr, g0, eve.distance_sq_m2(q));
      worst_eve = std::max(worst_eve, ev.rate_eve_each[k][n]);
      ev.rate_eve_guaranteed_each[k][n] = link_rate(pr, g0, disks[k].worst_distance_sq_m2(q));
      guaranteed_eve = std::max(guaranteed_eve, ev.rate_eve_guaranteed_each[k][n]);
    }
    ev.rate_eve[n] = worst_eve;
    ev.rate_eve_guaranteed[n] = guaranteed_eve;
    ev.secrecy_rate_bits_per_hz += ev.rate_bob[n] - worst_eve;
    ev.guaranteed_secrecy_rate_bits_per_hz += ev.rate_bob[n] - guaranteed_eve;
  }
  ev.avg_guaranteed_secrecy_rate_bps_hz = ev.guaranteed_secrecy_rate_bits_per_hz / slots;
  ev.avg_secrecy_rate_bps_hz = ev.secrecy_rate_bits_per_hz / slots;
  if (scenario.bandwidth_hz)
    ev.secrecy_bits = ev.avg_secrecy_rate_bps_hz * *scenario.bandwidth_hz * scenario.horizon_s;

  // Every family judges the plan; see families/.
  const std::vector<Vec2> path = flown_path(scenario, plan);
  // Eve's causality at the worst case of each disk (= rate_eve_each when every radius is 0).
  const EvalContext context{scenario, plan, ev.rate_relay, ev.rate_bob, ev.rate_eve_guaranteed_each, path};
  const auto& list = families();
  ev.measures.assign(list.size(), 0.0);
  for (size_t i = 0; i < list.size(); ++i) ev.violations[i] = list[i]->violation(context, &ev.measures[i]);
  ev.no_fly_violation_m = ev.measures[family_index("no_fly")];

  ev.max_violation = ev.violations.max();
  ev.feasible = ev.max_violation <= kFeasibilityTolerance;

  PathEnergy energy = path_energy(scenario.vehicle.propulsion, path, scenario.slot_s);
  ev.move_power_w = std::move(energy.move_power_w);
  ev.propulsion_energy_j = energy.energy_j;
  ev.mean_propulsion_power_w = energy.mean_power_w;
  ev.peak_propulsion_power_w = energy.peak_power_w;
  ev.propulsion_note = std::move(energy.note);
  auto per_joule = [&](double avg_rate_bps_hz) {
    return ev.propulsion_energy_j > 0.0 ? avg_rate_bps_hz * scenario.horizon_s / ev.propulsion_energy_j
                                        : std::numeric_limits<double>::quiet_NaN();
  };
  ev.secrecy_bits_per_hz_per_joule = per_joule(ev.avg_secrecy_rate_bps_hz);
  ev.guaranteed_secrecy_bits_per_hz_per_joule = per_joule(ev.avg_guaranteed_secrecy_rate_bps_hz);
  return ev;
}

}  // namespace uav_relay_planner
