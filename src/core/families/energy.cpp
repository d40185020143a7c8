// Battery budget: the propulsion energy of the flown path (fixed start, slots, fixed end; each
// move of length d costs P(d / slot_s) * slot_s, model/propulsion.h, the same number as
// Evaluation::propulsion_energy_j) is at most max_energy_j - energy_reserve_j. Off unless
// max_energy_j is set. Rotary wing only: a fixed-wing budget is refused (validate()).
//
// Rows (trajectory SCP and joint NLP): the convex energy bound of families/energy_bound.h (Zeng,
// Xu, Zhang 2019, Sec. III slack rows), exact at the current plan, so a current plan within the
// budget stays feasible and the SCP stays monotone.
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/families/energy_bound.h"
#include "uav_relay_planner/starts/least_energy.h"
#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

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
    // Every row is divided by the usable energy, so the energy row reads <= 1.
    EnergyBound bound = add_energy_bound(c.problem, sc, c.current, *c.positions, sc.usable_energy_j(), "energy.induced");
    if (bound.moves <= 0) return;
    c.problem.begin_constraints("energy.budget");
    bound.terms.upper = 1.0 - bound.constant;
    c.problem.add_row(std::move(bound.terms));
  }

  void validate(const Scenario& s) const override {
    if (s.energy_reserve_j) {
      const double r = *s.energy_reserve_j;
      if (!s.max_energy_j)
        throw InputError("energy_reserve_j", "needs max_energy_j (a reserve of a budget; got a reserve of " +
                         format_number(r) + " J and no budget)");
      if (!std::isfinite(r) || r < 0.0)
        throw InputError("energy_reserve_j", "must be a finite number >= 0 [J] or null for none (got " + format_number(r) + ")");
    }
    if (!s.max_energy_j) return;
    const double e = *s.max_energy_j;
    if (!std::isfinite(e) || e <= 0.0)
      throw InputError("max_energy_j", "must be a finite number > 0 [J] or null for none (got " + format_number(e) + ")");
    if (s.energy_reserve_j && *s.energy_reserve_j >= e)
      throw InputError("energy_reserve_j", "must be below max_energy_j (got " + format_number(*s.energy_reserve_j) +
                       " J of " + format_number(e) + " J)");
    if (s.vehicle.propulsion.kind != PropulsionKind::kRotaryWing)
      throw InputError("max_energy_j", "a budget is supported for vehicle.propulsion rotary_wing only (got " +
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
