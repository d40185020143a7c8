#include "uav_relay_planner/problems/trajectory_problem.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/problems/causality_block.h"
#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/problems/blocks.h"
#include "uav_relay_planner/families/energy_bound.h"
#include "uav_relay_planner/model/propulsion.h"

namespace uav_relay_planner {

namespace {

const double kLn2 = std::log(2.0);

// log2(1 + g/(A + z)) is convex in z; its tangent at z0 is a global lower bound (paper (Tayler)).
// Returns {value at z0, slope}; the bound is value + slope * (z - z0).
struct Tangent { double value, slope; };
Tangent rate_tangent(double g, double a, double z0) {
  return {rate_bps_hz(g / (a + z0)), -g / ((a + z0 + g) * (a + z0) * kLn2)};
}

struct LinkKm {
  Vec2 xy;     // node position [km]
  double a;    // vertical offset squared [km^2]
  explicit LinkKm(const GroundLink& link)
      : xy(link.node_xy / kMetresPerUnit), a(link.vertical_sq_m2 / (kMetresPerUnit * kMetresPerUnit)) {}
};

double snr_km2(double power_w, double ref_snr) { return power_w * ref_snr / (kMetresPerUnit * kMetresPerUnit); }

}  // namespace

TrajectoryProblem::TrajectoryProblem(const Scenario& scenario, const Plan& current, double energy_price)
    : scenario_(scenario), current_(current), slots_(current.slots()) {
  positions_ = PositionSet::add(problem_, scenario_, current_);
  add_family_rows(RowContext{Subproblem::kTrajectory, scenario_, current_, problem_, &positions_});
  add_slacks();
  add_reception_rates();
  bob_rate_ = add_receiver_rates("bob", scenario.bob, bob_slack_);
  for (size_t k = 0; k < scenario.eves.size(); ++k)
    eve_rate_.push_back(add_receiver_rates("eve" + std::to_string(k), scenario.eves[k], eve_slack_[k]));
  add_objective();
  if (energy_price > 0.0) add_energy_price(energy_price);
  add_causality();
}

// - (price / N) E^ub: the energy bound of energy_bound.h (exact at the current plan, above the true
// energy wherever its slack rows hold), so the subproblem's optimum is a true gain of
// rate - price E. Its constant (the blade-profile hover term) is dropped like the rates'.
void TrajectoryProblem::add_energy_price(double price) {
  if (scenario_.vehicle.propulsion.kind != PropulsionKind::kRotaryWing)
    throw InputError("objective", "secrecy_energy_efficiency needs vehicle.propulsion rotary_wing (got " +
                     std::string(propulsion_name(scenario_.vehicle.propulsion.kind)) + ")");
  const EnergyBound bound = add_energy_bound(problem_, scenario_, current_, positions_, 1.0, "objective.energy");
  for (nlp::Term term : bound.terms.terms) {
    term.a *= -price / slots_;
    problem_.add_objective(term);
  }
}

// slack[n] <= tangent of the squared horizontal distance at q_l (paper (lb2_a)/(lb2_b),
// constraints (ca_f)/(ca_g)): |q_l - p|^2 + 2 (q_l - p).(q - q_l) for Bob and an exactly known eve;
// for an eve's disk the tangent of s^2 (eve_disk.h), also a global lower bound, 0 over the disk.
void TrajectoryProblem::add_slacks() {
  auto add_slack_block = [&](const std::string& name, const EveDisk& disk, std::vector<int>& slack) {
    const EveDisk km = disk.in_units(kMetresPerUnit);
    slack.assign(slots_, -1);
    problem_.begin_constraints(name + ".slack");
    for (int n = scenario_.first_relay_slot(); n < slots_; ++n) {
      if (current_.relay_power_w[n] <= 0.0) continue;
      const Vec2 ql = current_.position(n) / kMetresPerUnit;
      const EveDisk::Tangent t = km.gap_sq_tangent(ql);
      slack[n] = problem_.add_variables(name + ".slack", 1, 0.0, nlp::kInf, t.value);
      nlp::Row row;
      row.terms.push_back(nlp::linear(slack[n], 1.0));
      row.terms.push_back(nlp::linear(positions_.x(n), -t.gradient.x()));
      row.terms.push_back(nlp::linear(positions_.y(n), -t.gradient.y()));
      row.upper = t.value - t.gradient.dot(ql);
      problem_.add_row(std::move(row));
    }
  };
  add_slack_block("bob", EveDisk(scenario_.bob, scenario_.altitude_m, 0.0), bob_slack_);
  eve_slack_.resize(scenario_.eves.size());
  for (size_t k = 0; k < scenario_.eves.size(); ++k)
    add_slack_block("eve" + std::to_string(k), EveDisk(scenario_, k), eve_slack_[k]);
}

// R_r^lb(q[n]) (lb_a) = value + slope (|q - a|^2 - z0): concave, as the chains need.
void TrajectoryProblem::add_reception_rates() {
  const double g0 = scenario_.ref_snr();
  const LinkKm alice(GroundLink(scenario_.alice, scenario_.altitude_m));
  reception_.assign(slots_, Expression{});
  for (int n = 0; n + 1 < slots_; ++n) {
    const double gs = snr_km2(current_.source_power_w[n], g0);
    if (gs <= 0.0) continue;
    const Vec2 ql = current_.position(n) / kMetresPerUnit;
    const double z0 = (ql - alice.xy).squaredNorm();
    const Tangent tr = rate_tangent(gs, alice.a, z0);
    reception_[n].terms.push_back(nlp::sq_dist(positions_.x(n), positions_.y(n), tr.slope, alice.xy.x(), alice.xy.y()));
    reception_[n].constant = tr.value - tr.slope * z0;
  }
}

// v[n] >= log2(1 + g/(A + slack[n])), convex in the slack.
std::vector<int> TrajectoryProblem::add_receiver_rates(const std::string& name, const Vec3& receiver,
                                                       const std::vector<int>& slack) {
  const double g0 = scenario_.ref_snr();
  const LinkKm rx(GroundLink(receiver, scenario_.altitude_m));
  std::vector<int> rate(slots_, -1);
  problem_.begin_constraints(name + ".rate");
  for (int n = scenario_.first_relay_slot(); n < slots_; ++n) {
    if (slack[n] < 0) continue;
    const double g = snr_km2(current_.relay_power_w[n], g0);
    rate[n] = add_rate_bound(problem_, name + ".rate", {nlp::slack_rate(slack[n], 1.0, g, rx.a)}, 0.0,
                             rate_bps_hz(g / (rx.a + problem_.start()[slack[n]])));
  }
  return rate;
}

// Maximise (1/N) sum_n [R_d^lb(q[n]) - max_k R_e,k[n]]; constants are dropped.
void TrajectoryProblem::add_objective() {
  const double g0 = scenario_.ref_snr();
  const double weight = 1.0 / slots_;
  const LinkKm bob(GroundLink(scenario_.bob, scenario_.altitude_m));
  const size_t eves = scenario_.eves.size();
  if (eves > 1) problem_.begin_constraints("eve_max");
  for (int n = scenario_.first_relay_slot(); n < slots_; ++n) {
    if (bob_slack_[n] < 0) continue;
    const double g = snr_km2(current_.relay_power_w[n], g0);
    const Vec2 ql = current_.position(n) / kMetresPerUnit;
    const Tangent tb = rate_tangent(g, bob.a, (ql - bob.xy).squaredNorm());
    problem_.add_objective(nlp::sq_dist(positions_.x(n), positions_.y(n), weight * tb.slope, bob.xy.x(), bob.xy.y()));
    std::vector<EveRate> rates(eves);
    for (size_t k = 0; k < eves; ++k) rates[k] = {eve_rate_[k][n], 1.0, 0.0, problem_.start()[eve_rate_[k][n]]};
    add_eve_max(problem_, weight, rates);
  }
}

void TrajectoryProblem::add_causality() {
  const double g0 = scenario_.ref_snr();
  const GroundLink source(scenario_.alice, scenario_.altitude_m);
  std::vector<double> inflow(slots_, 0.0);
  for (int n = 0; n < slots_; ++n)
    inflow[n] = link_rate(current_.source_power_w[n], g0, source.distance_sq_m2(current_.position(n)));
  // Each receiver's outflow at its worst case (Bob and exactly known eves: their own position);
  // each chain starts from the carried state.
  auto add_chain = [&](const std::string& name, const EveDisk& receiver, const std::vector<int>& rate,
                       const ChainStart& chain_start) {
    std::vector<double> outflow(slots_, 0.0);
    for (int n = 0; n < slots_; ++n)
      outflow[n] = link_rate(current_.relay_power_w[n], g0, receiver.worst_distance_sq_m2(current_.position(n)));
    add_causality_chain(problem_, name, reception_, rate, running_buffer(inflow, outflow, chain_start), chain_start);
  };
  add_chain("bob", EveDisk(scenario_.bob, scenario_.altitude_m, 0.0), bob_rate_, bob_chain_start(scenario_));
  for (size_t k = 0; k < scenario_.eves.size(); ++k)
    add_chain("eve" + std::to_string(k), EveDisk(scenario_, k), eve_rate_[k], eve_chain_start(scenario_, k));
}

Plan TrajectoryProblem::to_plan(const std::vector<double>& x) const {
  Plan plan = current_;
  positions_.write_to(x, plan);
  return plan;
}

}  // namespace uav_relay_planner
