// Average power budgets (paper (P1c)): sum_n p[n] <= N P for the source and for the relay.
#include "uav_relay_planner/families/family.h"

#include <algorithm>
#include <string>

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

class Budget final : public ConstraintFamily {
 public:
  explicit Budget(bool source) : source_(source) {}
  const char* name() const override { return source_ ? "source_budget" : "relay_budget"; }
  const char* scale() const override { return "N P"; }
  // (sum p - N P)+ / (N P)
  double violation(const EvalContext& c, double*) const override {
    const int slots = c.plan.slots();
    const double budget = source_ ? c.scenario.source_budget_w() : c.scenario.relay_budget_w();
    const std::vector<double>& power = source_ ? c.plan.source_power_w : c.plan.relay_power_w;
    double sum = 0.0;
    for (int n = 0; n < slots; ++n) sum += power[n];
    // Scaled by the mission's budget (the flown slots' share too, with an initial state): a
    // resumed horizon's few remaining joules are judged as the whole mission judges them.
    const double mission_w = dbm_to_w(source_ ? c.scenario.source_power_dbm : c.scenario.relay_power_dbm);
    return positive_part(sum - slots * budget) / (c.scenario.mission_slots() * mission_w);
  }
  RowPhase phase() const override { return RowPhase::kPowers; }
  // (1/N) sum u <= 1 in budget units, as a running sum spent[i] >= spent[i-1] + u[i]/N,
  // spent[last] <= 1. A dense budget row made MUMPS refactor and reallocate for seconds per
  // solve; the chain keeps rows short.
  void add_rows(const RowContext& c) const override {
    const PowerSet* set = source_ ? c.source : c.relay;
    if (!set) return;
    nlp::Problem& problem = c.problem;
    const int slots = c.current.slots(), first = set->first_index(), count = set->count();
    const int spent = problem.add_variables(std::string(name()) + ".spent", count, 0.0, 1.0, 0.0);
    problem.begin_constraints(name());
    double running = 0.0;
    for (int i = 0; i < count; ++i) {
      running += problem.start()[first + i] / slots;
      problem.set_variable(spent + i, 0.0, 1.0, std::min(running, 1.0));
      nlp::Row row;
      row.terms.push_back(nlp::linear(first + i, 1.0 / slots));
      row.terms.push_back(nlp::linear(spent + i, -1.0));
      if (i > 0) row.terms.push_back(nlp::linear(spent + i - 1, 1.0));
      row.upper = 0.0;
      problem.add_row(std::move(row));
    }
  }

 private:
  bool source_;
};

}  // namespace

const ConstraintFamily& source_budget_family() {
  static const Budget family(true);
  return family;
}

const ConstraintFamily& relay_budget_family() {
  static const Budget family(false);
  return family;
}

}  // namespace uav_relay_planner
