// A constraint family: one kind of feasibility rule, in one place. A family knows
//  - its rows in each subproblem it takes part in, linearised at the current plan where needed
//    (add_rows, on the variable sets of the subproblem);
//  - its violation for the evaluator, scaled so one tolerance fits all, and optionally a measure
//    in physical units (e.g. the deepest no-fly incursion in m);
//  - its scenario keys (declared with the family, read by the YAML loader) and their validation.
// Every family is listed once in the registry (registry.h); the evaluator, summary.json, the ROS
// plan message and the subproblems iterate over it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/families/subproblem.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/variables/variable_sets.h"

namespace uav_relay_planner {

// Causality at slot n is scaled by max(kCausalityScaleFloor_bits_per_hz, relay reception before
// slot n): what the relay forwards to Bob (and leaks to any eve) may exceed, at any slot, what it
// has received so far by at most kFeasibilityTolerance * max(1e-6, received so far) bits/Hz, i.e. a
// relative 1e-6 of the reception so far (not of the whole mission's), and
// never more than 1e-12 bits/Hz when the relay received (almost) nothing. So a feasible plan's
// secrecy never exceeds the relay's reception beyond that.
constexpr double kCausalityScaleFloor_bits_per_hz = 1e-6;

// What the evaluator has computed before the families are asked.
struct EvalContext {
  const Scenario& scenario;
  const Plan& plan;
  const std::vector<double>& rate_relay;                // R_r[n]
  const std::vector<double>& rate_bob;                  // R_b[n]
  const std::vector<std::vector<double>>& rate_eve_each;  // [k][n], each eve at its disk's worst case
  const std::vector<Vec2>& path;                        // flown_path(): fixed start, slots, fixed end
};

// The variable sets of the subproblem being built; a set is null where it is not optimised.
struct RowContext {
  Subproblem subproblem;
  const Scenario& scenario;
  const Plan& current;  // the linearisation point
  nlp::Problem& problem;
  const PositionSet* positions = nullptr;
  const PowerSet* source = nullptr;
  const PowerSet* relay = nullptr;
};

// Which variables a family's rows are on; a subproblem adds the position families' rows first,
// then the power families' (the order the rows have always had).
enum class RowPhase { kNone, kPositions, kPowers };

class ConstraintFamily {
 public:
  virtual ~ConstraintFamily() = default;
  // The key in Violations, summary.json and the ROS worst_constraint, e.g. "mobility".
  virtual const char* name() const = 0;
  // What the violation is divided by, e.g. "V = max_speed_mps * slot_s".
  virtual const char* scale() const = 0;
  // Scaled violation (>= 0, 0 = satisfied); `measure` receives the physical measure if the family
  // has one (measure_name() non-null).
  virtual double violation(const EvalContext& context, double* measure) const = 0;
  // E.g. "no_fly_violation_m"; null = none.
  virtual const char* measure_name() const { return nullptr; }
  virtual RowPhase phase() const { return RowPhase::kNone; }
  virtual void add_rows(const RowContext& /*context*/) const {}
  // Throws InputError naming the key and the rule (the family's keys, e.g. max_accel_mps2, are
  // entries of the settings table, io/scenario_schema.cpp).
  virtual void validate(const Scenario& /*scenario*/) const {}
};

}  // namespace uav_relay_planner
