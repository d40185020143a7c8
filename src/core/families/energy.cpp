// Battery budget: the propulsion energy of the flown path (fixed start, slots, fixed end; each
// move of length d costs P(d / slot_s) * slot_s, model/propulsion.h, the same number as
// Evaluation::propulsion_energy_j) is at most max_energy_j - energy_reserve_j. Off unless
// max_energy_j is set. Rotary wing only: a fixed-wing budget is refused (validate()).
//
// Rows (trajectory SCP and joint NLP), Zeng, Xu, Zhang 2019, Sec. III: with V_k = |d_k| / slot_s,
//   P(V) = P0 + 3 P0 V^2 / U_tip^2 + Pi y + c V^3,  c = d0 rho s A / 2,
// where the induced factor y_k >= 0 is a slack with y_k^-2 <= y_k^2 + V_k^2 / v0^2 (equality is the
// exact model; a larger y only costs more). The blade-profile and parasite terms are convex in the
// positions, Pi y_k is linear, and the slack row's right side (convex in y and d) is replaced by its
// first-order lower bound at the current plan: 2 y_l y - y_l^2 + (2 d_l.d - |d_l|^2) / (v0 slot_s)^2.
// That is a convex restriction, exact at the current plan (y = y_l there), so a current plan within
// the budget stays feasible and the SCP stays monotone.
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/starts/least_energy.h"
#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::FlownPoints;
using families_detail::positive_part;

// y(V) = sqrt(sqrt(1 + x^2) - x), x = V^2 / (2 v0^2), written without cancellation.
double induced_slack(double speed_mps, double v0_mps) {
  const double x = speed_mps * speed_mps / (2.0 * v0_mps * v0_mps);
  return 1.0 / std::sqrt(std::sqrt(1.0 + x * x) + x);
}

// The most energy any plan the mobility rows allow can use, with a 1 % margin over the grid's
// maximum: M slot_s max_{0 <= V <= Vmax} P(V). A budget above it makes the rows redundant.
double most_energy_j(const Scenario& s) {
  constexpr int kSteps = 2000;
  double most = 0.0;
  for (int i = 0; i <= kSteps; ++i) most = std::max(most, s.vehicle.propulsion.power_w(s.max_speed_mps * i / kSteps));
  return 1.01 * most * s.moves() * s.slot_s;
}

class Energy final : public ConstraintFamily {
 public:
  const char* name() const override { return "energy"; }
  const char* scale() const override { return "max_energy_j - energy_reserve_j"; }
  // No summary.json key of its own: the measure is Evaluation::propulsion_energy_j, already there.

  // (E - usable)+ / usable; the measure is E [J], with or without a budget.
  double violation(const EvalContext& c, double* measure) const override {
    const double energy_j = path_energy(c.scenario.vehicle.propulsion, c.path, c.scenario.slot_s).energy_j;
    if (measure) *measure = energy_j;
    if (!c.scenario.max_energy_j) return 0.0;
    const double usable = c.scenario.usable_energy_j();
    if (!std::isfinite(energy_j)) return 1.0;  // a move the model cannot fly is over any budget
    return positive_part(energy_j - usable) / usable;
  }

  RowPhase phase() const override { return RowPhase::kPositions; }

  void add_rows(const RowContext& c) const override {
    const Scenario& sc = c.scenario;
    if (!c.positions || !sc.max_energy_j || sc.vehicle.propulsion.kind != PropulsionKind::kRotaryWing) return;
    // A budget no plan can exceed: no rows, so the plan is the unconstrained one, bit for bit.
    if (sc.usable_energy_j() >= most_energy_j(sc)) return;
    const RotaryWingParams& rw = sc.vehicle.propulsion.rotary_wing;
    const double dt = sc.slot_s, usable = sc.usable_energy_j();
    const double p0 = rw.blade_profile_power_w(), pi = rw.induced_power_w();
    const double v0 = rw.hover_induced_velocity_mps(), tip = rw.tip_speed_mps();
    const double parasite = 0.5 * rw.fuselage_drag_ratio * rw.air_density_kg_m3 * rw.rotor_solidity * rw.rotor_disc_area_m2;
    const FlownPoints path(sc, c.current);
    const std::vector<int>& points = path.points;
    const int moves = static_cast<int>(points.size()) - 1;
    if (moves <= 0) return;
    const double k = kMetresPerUnit / dt;  // speed of a move of 1 km [m/s]
    // Every row is divided by the usable energy, so the energy row reads <= 1.
    const double a_square = 3.0 * p0 * dt * k * k / (tip * tip * usable);
    const double a_cube = parasite * dt * k * k * k / usable;
    const double a_slack = pi * dt / usable;
    // A floor well below the slack at any speed the mobility rows allow keeps y^-2 finite.
    const double floor = 0.5 * induced_slack(2.0 * sc.max_speed_mps, v0);
    const int y = c.problem.add_variables("energy.induced", moves, floor, nlp::kInf, 1.0);
    auto x_of = [&](int p) { return c.positions->x(p); };
    auto y_of = [&](int p) { return c.positions->y(p); };

    c.problem.begin_constraints("energy.induced");
    nlp::Row budget;
    double constant = moves * p0 * dt / usable;
    for (int j = 0; j < moves; ++j) {
      const int from = points[j], to = points[j + 1];
      const Vec2 d_km = (path.where(to) - path.where(from)) / kMetresPerUnit;
      const double speed = k * d_km.norm();
      const double yl = std::max(floor, induced_slack(speed, v0));
      c.problem.set_variable(y + j, floor, nlp::kInf, yl);

      // The move's convex terms, on the free end(s) of the move.
      if (path.fixed(from)) {
        const Vec2 f = path.where(from) / kMetresPerUnit;
        budget.terms.push_back(nlp::sq_dist(x_of(to), y_of(to), a_square, f.x(), f.y()));
        budget.terms.push_back(nlp::dist_cube(x_of(to), y_of(to), a_cube, f.x(), f.y()));
      } else if (path.fixed(to)) {
        const Vec2 t = path.where(to) / kMetresPerUnit;
        budget.terms.push_back(nlp::sq_dist(x_of(from), y_of(from), a_square, t.x(), t.y()));
        budget.terms.push_back(nlp::dist_cube(x_of(from), y_of(from), a_cube, t.x(), t.y()));
      } else {
        budget.terms.push_back(nlp::sq_diff(x_of(to), x_of(from), y_of(to), y_of(from), a_square));
        budget.terms.push_back(nlp::diff_cube(x_of(to), x_of(from), y_of(to), y_of(from), a_cube));
      }
      budget.terms.push_back(nlp::linear(y + j, a_slack));

      // s (y^-2 - 2 yl y - 2 k^2 d_l.d / v0^2) <= s (-yl^2 - k^2 |d_l|^2 / v0^2), s = yl^2 (rows ~ 1).
      const double s = yl * yl;
      const double w = 2.0 * k * k / (v0 * v0);  // per km^2 of d_l.d
      nlp::Row slack;
      slack.terms.push_back(nlp::inv_sq(y + j, s));
      slack.terms.push_back(nlp::linear(y + j, -2.0 * s * yl));
      double upper = -s * (yl * yl + k * k * d_km.squaredNorm() / (v0 * v0));
      for (int axis = 0; axis < 2; ++axis) {
        const double coef = -s * w * d_km[axis];  // times (to - from)[axis]
        if (path.fixed(to)) upper -= coef * path.where(to)[axis] / kMetresPerUnit;
        else slack.terms.push_back(nlp::linear(axis == 0 ? x_of(to) : y_of(to), coef));
        if (path.fixed(from)) upper += coef * path.where(from)[axis] / kMetresPerUnit;
        else slack.terms.push_back(nlp::linear(axis == 0 ? x_of(from) : y_of(from), -coef));
      }
      slack.upper = upper;
      c.problem.add_row(std::move(slack));
    }
    c.problem.begin_constraints("energy.budget");
    budget.upper = 1.0 - constant;
    c.problem.add_row(std::move(budget));
  }

  std::vector<ScenarioKey> keys() const override {
    return {{"max_energy_j", &Scenario::max_energy_j, "propulsion energy budget of the flown path [J], null = none"},
            {"energy_reserve_j", &Scenario::energy_reserve_j, "part of max_energy_j kept unused [J], null = 0"}};
  }

  void validate(const Scenario& s) const override {
    if (s.energy_reserve_j) {
      const double r = *s.energy_reserve_j;
      if (!s.max_energy_j)
        throw InputError("energy_reserve_j: needs max_energy_j (a reserve of a budget; got a reserve of " +
                         format_number(r) + " J and no budget)");
      if (!std::isfinite(r) || r < 0.0)
        throw InputError("energy_reserve_j: must be a finite number >= 0 [J] or null for none (got " + format_number(r) + ")");
    }
    if (!s.max_energy_j) return;
    const double e = *s.max_energy_j;
    if (!std::isfinite(e) || e <= 0.0)
      throw InputError("max_energy_j: must be a finite number > 0 [J] or null for none (got " + format_number(e) + ")");
    if (s.energy_reserve_j && *s.energy_reserve_j >= e)
      throw InputError("energy_reserve_j: must be below max_energy_j (got " + format_number(*s.energy_reserve_j) +
                       " J of " + format_number(e) + " J)");
    if (s.vehicle.propulsion.kind != PropulsionKind::kRotaryWing)
      throw InputError("max_energy_j: a budget is supported for vehicle.propulsion rotary_wing only (got " +
                       std::string(propulsion_name(s.vehicle.propulsion.kind)) +
                       "; the fixed wing's c2 / V term and its min_speed_mps need their own rows)");
    uav_relay_planner::validate(s.vehicle.propulsion);  // the floor below needs a valid model
    const LeastEnergy least = least_mission_energy(s);
    const double usable = s.usable_energy_j();
    if (usable < least.energy_j) {
      const std::string what = s.energy_reserve_j ? "max_energy_j - energy_reserve_j: " + format_number(usable) + " J"
                                                  : "max_energy_j: " + format_number(usable) + " J";
      throw InputError(what + " is below the least energy that can fly the mission, " + format_number(least.energy_j) +
                       " J (" + least.describe() + ")");
    }
  }
};

}  // namespace

const ConstraintFamily& energy_family() {
  static const Energy family;
  return family;
}

}  // namespace uav_relay_planner
