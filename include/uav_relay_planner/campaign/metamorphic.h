// Metamorphic relations of a plan mode over seeded random scenarios (issue 11): changes that can
// only help (more budget, more speed, more SNR) must not lower the result, and the result must not
// be below the plans the package could have returned instead (silent relay, static, ferry, the
// relay silenced where an eve out-hears Bob). Used by core_tests (a fast subset) and relay_campaign.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/planner.h"

namespace uav_relay_planner {

struct RandomScenarioOptions {
  int min_slots = 60;               // N drawn uniformly in [min_slots, max_slots]
  int max_slots = 150;
  double min_distance_m = 500.0;    // Alice-Bob horizontal distance drawn in [min, max]
  double max_distance_m = 3000.0;
  double max_budget_dbm = 30.0;     // each budget drawn in [0, max_budget_dbm]
};

// A valid scenario from `seed`: Alice at the origin, Bob at a random distance and bearing, 1 to 3
// eves around them, a horizon of 0.6 to 2.5 times the Alice-Bob flight time, fixed endpoints near
// Alice and Bob (when reachable) or free ones, the paper's altitude, speed and reference SNR.
Scenario random_scenario(unsigned seed, const RandomScenarioOptions& options = {});

// One relation: `result` must be at least `bound` (average secrecy rates [bps/Hz]) minus the tolerance.
struct Relation {
  std::string name;    // e.g. "budget+10dB >= base"
  double result = 0.0;
  double bound = 0.0;
  bool holds = true;
};

struct RelationReport {
  double base_rate_bps_hz = 0.0;
  bool base_feasible = false;
  std::vector<Relation> relations;
  std::string failures() const;  // "name: result < bound; ..." of the broken ones, "" if none
};

// Tolerance on every relation: kRelationAbsTolerance + kRelationRelTolerance * |bound|.
constexpr double kRelationAbsTolerance = 1e-5;
constexpr double kRelationRelTolerance = 1e-3;

// Plans `scenario` with `mode` and its variants (+10 dB both budgets, 1.5x max_speed_mps,
// +20 dB ref_snr_db), the static relay and the ferry (free endpoints only), and checks: each
// variant >= base; base feasible; base >= 0, >= static, >= ferry, >= its plan with the relay
// silenced where an eve out-hears Bob.
RelationReport check_relations(const Scenario& scenario, const PlannerOptions& options, PlanMode mode);

// Issue 20, monotone at any SNR: `scenario` planned at ref_snr_db 80, 90, ..., 200 dB and at both
// budgets -20, -10, ..., 60 dBm; each sweep is one relation, holding when no step's rate is below
// the step before it (result and bound: the worst step's). Points outside validate() are skipped.
std::vector<Relation> check_sweep_relations(const Scenario& scenario, const PlannerOptions& options, PlanMode mode);

}  // namespace uav_relay_planner
