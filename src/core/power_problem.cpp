#include "uav_relay_planner/problems/power_problem.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/channel.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/problems/shared_blocks.h"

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

}  // namespace

PowerProblem::PowerProblem(const Scenario& scenario, const Plan& current, const PowerMask& mask)
    : scenario_(scenario), current_(current), mask_(mask), slots_(current.slots()) {
  relay_snr_ = unit_snr(scenario, current, scenario.alice, scenario.source_budget_w());
  bob_snr_ = unit_snr(scenario, current, scenario.bob, scenario.relay_budget_w());
  for (const Vec3& eve : scenario.eves) eve_snr_.push_back(unit_snr(scenario, current, eve, scenario.relay_budget_w()));
  add_powers();
  add_budgets();
  add_objective();
  add_causality();
}

void PowerProblem::add_powers() {
  const double cap = slots_;  // no slot can use more than the whole budget
  source_ = problem_.add_variables("source_power", slots_ - 1, 0.0, cap, 0.0);
  relay_ = problem_.add_variables("relay_power", slots_ - 1, 0.0, cap, 0.0);
  auto allowed = [](const std::vector<bool>& may_send, int n) { return may_send.empty() || may_send[n]; };
  for (int n = 0; n + 1 < slots_; ++n) {
    const double upper = allowed(mask_.source_may_send, n) ? cap : 0.0;
    problem_.set_variable(source_ + n, 0.0, upper,
                          std::clamp(current_.source_power_w[n] / scenario_.source_budget_w(), 0.0, upper));
  }
  for (int n = 1; n < slots_; ++n) {
    const double upper = allowed(mask_.relay_may_send, n) ? cap : 0.0;
    problem_.set_variable(relay_ + n - 1, 0.0, upper,
                          std::clamp(current_.relay_power_w[n] / scenario_.relay_budget_w(), 0.0, upper));
  }
}

// Paper (P1c), one running-sum chain per transmitter.
void PowerProblem::add_budgets() {
  add_budget_chain(problem_, "source_budget", source_, slots_ - 1, slots_);
  add_budget_chain(problem_, "relay_budget", relay_, slots_ - 1, slots_);
}

void PowerProblem::add_objective() {
  const double weight = 1.0 / slots_;
  const size_t eves = scenario_.eves.size();
  if (eves > 1) problem_.begin_constraints("eve_max");
  for (int n = 1; n < slots_; ++n) {
    const int u = relay_ + n - 1;
    const double u0 = problem_.start()[u];
    problem_.add_objective(nlp::power_rate(u, weight, bob_snr_[n]));
    if (eves == 1) {
      problem_.add_objective(nlp::linear(u, -weight * linearise(eve_snr_[0][n], u0).slope));
      continue;
    }
    double worst = 0.0;
    for (size_t k = 0; k < eves; ++k) worst = std::max(worst, rate_bps_hz(eve_snr_[k][n] * u0));
    const int t = problem_.add_variables("eve_max", 1, 0.0, nlp::kInf, worst);
    problem_.add_objective(nlp::linear(t, -weight));
    for (size_t k = 0; k < eves; ++k) {
      const Linearised lin = linearise(eve_snr_[k][n], u0);
      nlp::Row row;
      row.terms.push_back(nlp::linear(u, lin.slope));
      row.terms.push_back(nlp::linear(t, -1.0));
      row.upper = -lin.intercept;
      problem_.add_row(std::move(row));
    }
  }
}

// Inflow log2(1 + a u_s[n]) stays concave; each outflow v[n] >= tangent of the
// receiver's rate at the current relay power (an upper bound of the true rate).
void PowerProblem::add_causality() {
  const std::vector<double> start = problem_.start();
  std::vector<double> inflow_rate(slots_, 0.0);
  std::vector<Expression> inflow(slots_);
  for (int n = 0; n + 1 < slots_; ++n) {
    inflow_rate[n] = rate_bps_hz(relay_snr_[n] * start[source_ + n]);
    inflow[n].terms.push_back(nlp::power_rate(source_ + n, 1.0, relay_snr_[n]));
  }
  auto add_chain = [&](const std::string& name, const std::vector<double>& out_snr) {
    std::vector<double> outflow_rate(slots_, 0.0);
    std::vector<int> outflow(slots_, -1);
    problem_.begin_constraints(name + ".rate");
    for (int n = 1; n < slots_; ++n) {
      const int u = relay_ + n - 1;
      const Linearised lin = linearise(out_snr[n], start[u]);
      outflow_rate[n] = lin.intercept + lin.slope * start[u];
      outflow[n] = problem_.add_variables(name + ".rate", 1, 0.0, nlp::kInf, outflow_rate[n]);
      nlp::Row row;
      row.terms.push_back(nlp::linear(u, lin.slope));
      row.terms.push_back(nlp::linear(outflow[n], -1.0));
      row.upper = -lin.intercept;
      problem_.add_row(std::move(row));
    }
    add_causality_chain(problem_, name, inflow, outflow, running_buffer(inflow_rate, outflow_rate));
  };
  add_chain("bob", bob_snr_);
  for (size_t k = 0; k < eve_snr_.size(); ++k) add_chain("eve" + std::to_string(k), eve_snr_[k]);
}

Plan PowerProblem::to_plan(const std::vector<double>& x) const {
  Plan plan = current_;
  std::fill(plan.source_power_w.begin(), plan.source_power_w.end(), 0.0);
  std::fill(plan.relay_power_w.begin(), plan.relay_power_w.end(), 0.0);
  for (int n = 0; n + 1 < slots_; ++n) plan.source_power_w[n] = std::max(0.0, x[source_ + n]) * scenario_.source_budget_w();
  for (int n = 1; n < slots_; ++n) plan.relay_power_w[n] = std::max(0.0, x[relay_ + n - 1]) * scenario_.relay_budget_w();
  return plan;
}

}  // namespace uav_relay_planner
