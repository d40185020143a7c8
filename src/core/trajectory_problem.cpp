#include "uav_relay_planner/problems/trajectory_problem.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/channel.h"
#include "uav_relay_planner/problems/causality_block.h"

namespace uav_relay_planner {

namespace {

const double kLn2 = std::log(2.0);

// log2(1 + g/(A + z)) is convex in z; its tangent at z0 is a global lower bound (paper (Tayler)).
// Returns {value at z0, slope}; the bound is value + slope * (z - z0).
struct Tangent { double value, slope; };
Tangent rate_tangent(double g, double a, double z0) {
  return {std::log2(1.0 + g / (a + z0)), -g / ((a + z0 + g) * (a + z0) * kLn2)};
}

struct LinkKm {
  Vec2 xy;     // node position [km]
  double a;    // vertical offset squared [km^2]
  explicit LinkKm(const GroundLink& link)
      : xy(link.node_xy / kMetresPerUnit), a(link.vertical_sq_m2 / (kMetresPerUnit * kMetresPerUnit)) {}
};

double snr_km2(double power_w, double ref_snr) { return power_w * ref_snr / (kMetresPerUnit * kMetresPerUnit); }

}  // namespace

TrajectoryProblem::TrajectoryProblem(const Scenario& scenario, const Plan& current)
    : scenario_(scenario), current_(current), slots_(current.slots()) {
  add_positions();
  add_mobility();
  add_slacks();
  add_objective();
  add_causality();
}

void TrajectoryProblem::add_positions() {
  x_ = problem_.add_variables("x_km", slots_, -nlp::kInf, nlp::kInf, 0.0);
  y_ = problem_.add_variables("y_km", slots_, -nlp::kInf, nlp::kInf, 0.0);
  for (int n = 0; n < slots_; ++n) {
    problem_.start()[x_ + n] = current_.x_m[n] / kMetresPerUnit;
    problem_.start()[y_ + n] = current_.y_m[n] / kMetresPerUnit;
  }
}

// Rows are |.|^2 / V^2 <= 1 so every mobility row has unit scale.
void TrajectoryProblem::add_mobility() {
  const double step = scenario_.step_m() / kMetresPerUnit;
  const double inv_step_sq = 1.0 / (step * step);
  problem_.begin_constraints("mobility");
  for (int n = 0; n + 1 < slots_; ++n) {
    nlp::Row row;
    row.terms.push_back(nlp::sq_diff(x_ + n + 1, x_ + n, y_ + n + 1, y_ + n, inv_step_sq));
    row.upper = 1.0;
    problem_.add_row(std::move(row));
  }
  auto endpoint = [&](const char* name, const std::optional<Vec2>& point, int slot) {
    if (!point) return;
    problem_.begin_constraints(name);
    nlp::Row row;
    const Vec2 p = *point / kMetresPerUnit;
    row.terms.push_back(nlp::sq_dist(x_ + slot, y_ + slot, inv_step_sq, p.x(), p.y()));
    row.upper = 1.0;
    problem_.add_row(std::move(row));
  };
  endpoint("start", scenario_.start, 0);
  endpoint("end", scenario_.end, slots_ - 1);
}

// slack[n] <= |q_l - p|^2 + 2 (q_l - p).(q - q_l)  (paper (lb2_a)/(lb2_b), constraints (ca_f)/(ca_g)).
void TrajectoryProblem::add_slacks() {
  auto add_slack_block = [&](const std::string& name, const GroundLink& link, std::vector<int>& slack) {
    const LinkKm node(link);
    slack.assign(slots_, -1);
    problem_.begin_constraints(name + ".slack");
    for (int n = 1; n < slots_; ++n) {
      if (current_.relay_power_w[n] <= 0.0) continue;
      const Vec2 ql = current_.position(n) / kMetresPerUnit;
      const Vec2 diff = ql - node.xy;
      slack[n] = problem_.add_variables(name + ".slack", 1, 0.0, nlp::kInf, diff.squaredNorm());
      nlp::Row row;
      row.terms.push_back(nlp::linear(slack[n], 1.0));
      row.terms.push_back(nlp::linear(x_ + n, -2.0 * diff.x()));
      row.terms.push_back(nlp::linear(y_ + n, -2.0 * diff.y()));
      row.upper = diff.squaredNorm() - 2.0 * diff.dot(ql);
      problem_.add_row(std::move(row));
    }
  };
  add_slack_block("bob", GroundLink(scenario_.bob, scenario_.altitude_m), bob_slack_);
  eve_slack_.resize(scenario_.eves.size());
  for (size_t k = 0; k < scenario_.eves.size(); ++k)
    add_slack_block("eve" + std::to_string(k), GroundLink(scenario_.eves[k], scenario_.altitude_m), eve_slack_[k]);
}

// Maximise (1/N) sum_n [R_d^lb(q[n]) - max_k R_e,k(tau_k[n])]; constants are dropped.
void TrajectoryProblem::add_objective() {
  const double g0 = scenario_.ref_snr();
  const double weight = 1.0 / slots_;
  const LinkKm bob(GroundLink(scenario_.bob, scenario_.altitude_m));
  const size_t eves = scenario_.eves.size();
  eve_max_.assign(slots_, -1);
  if (eves > 1) problem_.begin_constraints("eve_max");
  for (int n = 1; n < slots_; ++n) {
    if (bob_slack_[n] < 0) continue;
    const double g = snr_km2(current_.relay_power_w[n], g0);
    const Vec2 ql = current_.position(n) / kMetresPerUnit;
    const Tangent tb = rate_tangent(g, bob.a, (ql - bob.xy).squaredNorm());
    problem_.add_objective(nlp::sq_dist(x_ + n, y_ + n, weight * tb.slope, bob.xy.x(), bob.xy.y()));
    if (eves == 1) {
      const LinkKm eve(GroundLink(scenario_.eves[0], scenario_.altitude_m));
      problem_.add_objective(nlp::slack_rate(eve_slack_[0][n], -weight, g, eve.a));
      continue;
    }
    double worst = 0.0;
    for (size_t k = 0; k < eves; ++k) {
      const LinkKm eve(GroundLink(scenario_.eves[k], scenario_.altitude_m));
      worst = std::max(worst, std::log2(1.0 + g / (eve.a + problem_.start()[eve_slack_[k][n]])));
    }
    eve_max_[n] = problem_.add_variables("eve_max", 1, 0.0, nlp::kInf, worst);
    problem_.add_objective(nlp::linear(eve_max_[n], -weight));
    for (size_t k = 0; k < eves; ++k) {
      const LinkKm eve(GroundLink(scenario_.eves[k], scenario_.altitude_m));
      nlp::Row row;
      row.terms.push_back(nlp::slack_rate(eve_slack_[k][n], 1.0, g, eve.a));
      row.terms.push_back(nlp::linear(eve_max_[n], -1.0));
      row.upper = 0.0;
      problem_.add_row(std::move(row));
    }
  }
}

// Bob's and every Eve's chain: outflow log2(1 + g/(A + slack)) against inflow R_r^lb (lb_a).
void TrajectoryProblem::add_causality() {
  const double g0 = scenario_.ref_snr();
  const GroundLink source(scenario_.alice, scenario_.altitude_m);
  const LinkKm alice(source);
  std::vector<double> inflow(slots_, 0.0);
  for (int n = 0; n < slots_; ++n)
    inflow[n] = link_rate(current_.source_power_w[n], g0, source.distance_sq_m2(current_.position(n)));
  auto add_chain = [&](const std::string& name, const GroundLink& receiver, const std::vector<int>& slack) {
    const LinkKm rx(receiver);
    std::vector<double> outflow(slots_, 0.0);
    for (int n = 0; n < slots_; ++n)
      outflow[n] = link_rate(current_.relay_power_w[n], g0, receiver.distance_sq_m2(current_.position(n)));
    auto terms = [&](int slot, nlp::Row& row) {
      double constant = 0.0;
      const double gs = snr_km2(current_.source_power_w[slot], g0);
      if (gs > 0.0) {
        const Vec2 ql = current_.position(slot) / kMetresPerUnit;
        const double z0 = (ql - alice.xy).squaredNorm();
        const Tangent tr = rate_tangent(gs, alice.a, z0);
        // -R_r^lb = -(value - slope z0) - slope |q - a|^2
        row.terms.push_back(nlp::sq_dist(x_ + slot, y_ + slot, -tr.slope, alice.xy.x(), alice.xy.y()));
        constant += tr.value - tr.slope * z0;
      }
      const int next = slot + 1;
      if (slack[next] >= 0)
        row.terms.push_back(nlp::slack_rate(slack[next], 1.0, snr_km2(current_.relay_power_w[next], g0), rx.a));
      return constant;
    };
    add_causality_chain(problem_, name, slots_, terms, running_buffer(inflow, outflow));
  };
  add_chain("bob", GroundLink(scenario_.bob, scenario_.altitude_m), bob_slack_);
  for (size_t k = 0; k < scenario_.eves.size(); ++k)
    add_chain("eve" + std::to_string(k), GroundLink(scenario_.eves[k], scenario_.altitude_m), eve_slack_[k]);
}

Plan TrajectoryProblem::to_plan(const std::vector<double>& x) const {
  Plan plan = current_;
  for (int n = 0; n < slots_; ++n) {
    plan.x_m[n] = x[x_ + n] * kMetresPerUnit;
    plan.y_m[n] = x[y_ + n] * kMetresPerUnit;
  }
  return plan;
}

}  // namespace uav_relay_planner
