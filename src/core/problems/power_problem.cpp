#include "uav_relay_planner/problems/power_problem.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/problems/blocks.h"

namespace uav_relay_planner {

namespace {

const double kLn2 = std::log(2.0);

// Tangent of the concave log2(1 + s u) at u0: value(u) <= intercept + slope * u.
struct Linearised { double intercept, slope; };
Linearised linearise(double snr_per_unit, double u0) {
  const double slope = snr_per_unit / ((1.0 + snr_per_unit * u0) * kLn2);
  return {rate_bps_hz(snr_per_unit * u0) - slope * u0, slope};
}

std::vector<double> unit_snr(const Scenario& s, const Plan& plan, const Vec3& node, double budget_w) {
  const GroundLink link(node, s.altitude_m);
  std::vector<double> snr(plan.slots());
  for (int n = 0; n < plan.slots(); ++n) snr[n] = budget_w * s.ref_snr() / link.distance_sq_m2(plan.position(n));
  return snr;
}

// Eve k's SNR per unit budget at its worst case in each slot (the nominal one when r = 0).
std::vector<double> eve_unit_snr(const Scenario& s, const Plan& plan, size_t k) {
  const EveDisk disk(s, k);
  std::vector<double> snr(plan.slots());
  for (int n = 0; n < plan.slots(); ++n)
    snr[n] = s.relay_budget_w() * s.ref_snr() / disk.worst_distance_sq_m2(plan.position(n));
  return snr;
}

}  // namespace

PowerProblem::PowerProblem(const Scenario& scenario, const Plan& current, const PowerMask& mask)
    : scenario_(scenario), current_(current), slots_(current.slots()) {
  relay_snr_ = unit_snr(scenario, current, scenario.alice, scenario.source_budget_w());
  bob_snr_ = unit_snr(scenario, current, scenario.bob, scenario.relay_budget_w());
  for (size_t k = 0; k < scenario.eves.size(); ++k) eve_snr_.push_back(eve_unit_snr(scenario, current, k));
  source_ = PowerSet::add(problem_, scenario_, current_, PowerSet::Transmitter::kSource, mask.source_may_send);
  relay_ = PowerSet::add(problem_, scenario_, current_, PowerSet::Transmitter::kRelay, mask.relay_may_send);
  add_family_rows(RowContext{Subproblem::kPower, scenario_, current_, problem_, nullptr, &source_, &relay_});
  add_objective();
  add_causality();
}

void PowerProblem::add_objective() {
  const double weight = 1.0 / slots_;
  const size_t eves = scenario_.eves.size();
  if (eves > 1) problem_.begin_constraints("eve_max");
  for (int n = relay_.first_slot(); n < slots_; ++n) {
    const int u = relay_.index(n);
    const double u0 = problem_.start()[u];
    problem_.add_objective(nlp::power_rate(u, weight, bob_snr_[n]));
    std::vector<EveRate> rates(eves);
    for (size_t k = 0; k < eves; ++k) {
      const Linearised lin = linearise(eve_snr_[k][n], u0);
      rates[k] = {u, lin.slope, -lin.intercept, rate_bps_hz(eve_snr_[k][n] * u0)};
    }
    add_eve_max(problem_, weight, rates);
  }
}

// Inflow log2(1 + a u_s[n]) stays concave; each outflow v[n] >= tangent of the
// receiver's rate at the current relay power (an upper bound of the true rate).
void PowerProblem::add_causality() {
  const std::vector<double> start = problem_.start();
  std::vector<double> inflow_rate(slots_, 0.0);
  std::vector<Expression> inflow(slots_);
  for (int n = 0; n + 1 < slots_; ++n) {
    inflow_rate[n] = rate_bps_hz(relay_snr_[n] * start[source_.index(n)]);
    inflow[n].terms.push_back(nlp::power_rate(source_.index(n), 1.0, relay_snr_[n]));
  }
  auto add_chain = [&](const std::string& name, const std::vector<double>& out_snr, const ChainStart& chain_start) {
    std::vector<double> outflow_rate(slots_, 0.0);
    std::vector<int> outflow(slots_, -1);
    problem_.begin_constraints(name + ".rate");
    for (int n = relay_.first_slot(); n < slots_; ++n) {
      const int u = relay_.index(n);
      const Linearised lin = linearise(out_snr[n], start[u]);
      outflow_rate[n] = lin.intercept + lin.slope * start[u];
      outflow[n] = add_rate_bound(problem_, name + ".rate", {nlp::linear(u, lin.slope)}, -lin.intercept, outflow_rate[n]);
    }
    add_causality_chain(problem_, name, inflow, outflow, running_buffer(inflow_rate, outflow_rate, chain_start),
                        chain_start);
  };
  add_chain("bob", bob_snr_, bob_chain_start(scenario_));
  for (size_t k = 0; k < eve_snr_.size(); ++k)
    add_chain("eve" + std::to_string(k), eve_snr_[k], eve_chain_start(scenario_, k));
}

Plan PowerProblem::to_plan(const std::vector<double>& x) const {
  Plan plan = current_;
  source_.write_to(x, plan);
  relay_.write_to(x, plan);
  return plan;
}

}  // namespace uav_relay_planner
