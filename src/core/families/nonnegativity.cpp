// Non-negative powers and the silent slots (paper (P1d) and the slot layout).
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <cmath>

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

// Powers are >= 0, and the two silent slots are silent: the source cannot usefully send in the
// last slot nor the relay in the first. In the subproblems this is the power sets' bounds and
// layout (variable_sets.h), so the family adds no rows.
class Nonnegativity final : public ConstraintFamily {
 public:
  const char* name() const override { return "nonnegativity"; }
  const char* scale() const override { return "P"; }
  // max(-p)+ / P, also |ps[N-1]| / Ps and |pr[0]| / Pr
  double violation(const EvalContext& c, double*) const override {
    const int slots = c.plan.slots();
    const double ps_budget = c.scenario.source_budget_w(), pr_budget = c.scenario.relay_budget_w();
    double negative = 0.0;
    for (int n = 0; n < slots; ++n)
      negative = std::max({negative, -c.plan.source_power_w[n] / ps_budget, -c.plan.relay_power_w[n] / pr_budget});
    negative = std::max(negative, std::abs(c.plan.source_power_w[slots - 1]) / ps_budget);
    // With a buffer carried in (model/initial_state.h) the relay may send in slot 0.
    if (c.scenario.first_relay_slot() > 0) negative = std::max(negative, std::abs(c.plan.relay_power_w[0]) / pr_budget);
    return positive_part(negative);
  }
};

}  // namespace

const ConstraintFamily& nonnegativity_family() {
  static const Nonnegativity family;
  return family;
}

}  // namespace uav_relay_planner
