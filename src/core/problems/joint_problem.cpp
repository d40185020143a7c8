#include "uav_relay_planner/problems/joint_problem.h"

#include <algorithm>
#include <string>

#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/problems/blocks.h"

namespace uav_relay_planner {

namespace {

// A link's rate as a term in (x, y, u): log2(1 + u P g0 / (A + |q - p|^2)), lengths in km,
// power u in budget units P.
nlp::Term rate_term(int x, int y, int u, double weight, const Vec3& node, const Scenario& s, double budget_w) {
  const GroundLink link(node, s.altitude_m);
  const double km2 = kMetresPerUnit * kMetresPerUnit;
  return nlp::joint_rate(x, y, u, weight, budget_w * s.ref_snr() / km2, link.vertical_sq_m2 / km2,
                         link.node_xy.x() / kMetresPerUnit, link.node_xy.y() / kMetresPerUnit);
}

// Width of the band outside an eve's disk where its worst-case distance is smoothed [m]: wide
// enough for a smooth Hessian, narrow enough that the rate is exact a few metres out.
constexpr double kDiskSmoothing_m = 5.0;

// Eve k's worst-case rate: the exact nominal term when r = 0 (today's problem, unchanged), else
// the smoothed distance to the disk point nearest the UAV (never above the exact worst case).
nlp::Term eve_rate_term(int x, int y, int u, double weight, const Scenario& s, size_t k, double budget_w) {
  if (s.eve_radius_m(k) <= 0.0) return rate_term(x, y, u, weight, s.eves[k], s, budget_w);
  const EveDisk km = EveDisk(s, k).in_units(kMetresPerUnit);
  const double km2 = kMetresPerUnit * kMetresPerUnit;
  return nlp::disk_rate(x, y, u, weight, budget_w * s.ref_snr() / km2, km.vertical_sq_m2, km.center_xy.x(),
                        km.center_xy.y(), km.radius_m, std::min(km.radius_m, kDiskSmoothing_m / kMetresPerUnit));
}

}  // namespace

JointProblem::JointProblem(const Scenario& scenario, const Plan& start, double trust_radius_m)
    : scenario_(scenario), start_(start), slots_(start.slots()) {
  positions_ = PositionSet::add(problem_, scenario_, start_);
  if (trust_radius_m > 0.0) {
    const double r = trust_radius_m / kMetresPerUnit;
    for (int n = 0; n < slots_; ++n) {
      for (const int i : {positions_.x(n), positions_.y(n)}) {
        const double at = problem_.start()[i];
        problem_.set_variable(i, std::max(problem_.lower()[i], at - r), std::min(problem_.upper()[i], at + r), at);
      }
    }
  }
  source_ = PowerSet::add(problem_, scenario_, start_, PowerSet::Transmitter::kSource);
  relay_ = PowerSet::add(problem_, scenario_, start_, PowerSet::Transmitter::kRelay);
  add_family_rows(RowContext{Subproblem::kJoint, scenario_, start_, problem_, &positions_, &source_, &relay_});
  add_objective_and_rates();
}

// Objective (1/N) sum [R_b - max_k R_e,k] with the exact rates; each receiver's rate is a
// variable v >= R(q, u) that also feeds its causality chain against the exact reception rate.
void JointProblem::add_objective_and_rates() {
  const Scenario& s = scenario_;
  const double weight = 1.0 / slots_, pr = s.relay_budget_w();
  const std::vector<double>& x0 = problem_.start();
  std::vector<Expression> inflow(slots_);
  std::vector<double> inflow_rate(slots_, 0.0);
  for (int n = 0; n + 1 < slots_; ++n) {
    inflow[n].terms.push_back(rate_term(positions_.x(n), positions_.y(n), source_.index(n), 1.0, s.alice, s, s.source_budget_w()));
    inflow_rate[n] = link_rate(start_.source_power_w[n], s.ref_snr(),
                               GroundLink(s.alice, s.altitude_m).distance_sq_m2(start_.position(n)));
  }
  // Receiver `eve` (-1 = Bob): v[n] >= its rate, and its causality chain from the carried state.
  auto receiver_rates = [&](const std::string& name, int eve, std::vector<double>& start_rate,
                            const ChainStart& chain_start) {
    const EveDisk receiver = eve < 0 ? EveDisk(s.bob, s.altitude_m, 0.0) : EveDisk(s, eve);
    std::vector<int> rate(slots_, -1);
    start_rate.assign(slots_, 0.0);
    problem_.begin_constraints(name + ".rate");
    for (int n = relay_.first_slot(); n < slots_; ++n) {
      start_rate[n] = link_rate(x0[relay_.index(n)] * pr, s.ref_snr(), receiver.worst_distance_sq_m2(start_.position(n)));
      const nlp::Term term = eve < 0 ? rate_term(positions_.x(n), positions_.y(n), relay_.index(n), 1.0, s.bob, s, pr)
                                     : eve_rate_term(positions_.x(n), positions_.y(n), relay_.index(n), 1.0, s, eve, pr);
      rate[n] = add_rate_bound(problem_, name + ".rate", {term}, 0.0, start_rate[n]);
    }
    add_causality_chain(problem_, name, inflow, rate, running_buffer(inflow_rate, start_rate, chain_start), chain_start);
    return rate;
  };
  std::vector<double> ignored;
  receiver_rates("bob", -1, ignored, bob_chain_start(s));
  std::vector<std::vector<int>> eve_rate;
  std::vector<std::vector<double>> eve_start(s.eves.size());
  for (size_t k = 0; k < s.eves.size(); ++k)
    eve_rate.push_back(receiver_rates("eve" + std::to_string(k), static_cast<int>(k), eve_start[k], eve_chain_start(s, k)));

  if (s.eves.size() > 1) problem_.begin_constraints("eve_max");
  for (int n = relay_.first_slot(); n < slots_; ++n) {
    problem_.add_objective(rate_term(positions_.x(n), positions_.y(n), relay_.index(n), weight, s.bob, s, pr));
    std::vector<EveRate> rates(s.eves.size());
    for (size_t k = 0; k < s.eves.size(); ++k) rates[k] = {eve_rate[k][n], 1.0, 0.0, eve_start[k][n]};
    add_eve_max(problem_, weight, rates);
  }
}

Plan JointProblem::to_plan(const std::vector<double>& x) const {
  Plan plan = start_;
  positions_.write_to(x, plan);
  source_.write_to(x, plan);
  relay_.write_to(x, plan);
  return plan;
}

}  // namespace uav_relay_planner
