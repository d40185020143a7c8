// Replanning a mission under way: the slots already flown stay as they were, the rest is planned
// again (on a new picture: an eavesdropper that moved, say) from the state at the splice, and the
// two are joined into one plan of the whole mission that the evaluator checks as a whole.
#pragma once

#include <optional>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Slots that end at or before at_s: floor(at_s / slot_s) (to 1e-9 of a slot). Throws InputError
// naming `field` unless at least one slot is flown and at least two are left to plan.
int kept_slots_at(const Scenario& mission, double at_s, const std::string& field = "at_s");

// The state after the first `kept` slots of `plan` have been flown in `mission`: the rates, and
// so each eve's information (at the worst case of her uncertainty disk), are those of mission's
// nodes. Throws InputError on a bad shape.
InitialState state_after(const Scenario& mission, const Plan& plan, int kept);

// The remaining horizon as a scenario of its own: N - kept slots, start = the last kept slot's
// position, initial_state = state_after(mission, plan, kept), every other field mission's.
// velocity_mps, when given (a measured velocity, e.g. odometry), replaces the state's velocity,
// which is otherwise the last kept move's (what an acceleration limit's first hop starts from).
Scenario remaining_scenario(const Scenario& mission, const Plan& plan, int kept,
                            const std::optional<Vec2>& velocity_mps = std::nullopt);

// Slots [from, from + count) of a plan.
Plan slice(const Plan& plan, int from, int count);
// The first `kept` slots of `flown` followed by every slot of `rest`.
Plan join(const Plan& flown, int kept, const Plan& rest);

struct ReplanResult {
  SolveResult mission;    // the whole mission: flown slots, then the new plan; evaluated on the
                          // mission scenario; history = the remaining horizon's solve
  int kept_slots = 0;     // slots kept from the old plan; the new plan starts at slot index kept_slots
  Evaluation old_plan;    // the old plan kept unchanged, evaluated on the mission scenario
  std::string chosen;     // the candidate returned: "kept", "warm" or "fresh" (see replan())
};

// Replans `mission` after the first `kept` slots of `old_plan` were flown. Candidates, each planned
// and judged on remaining_scenario(), the feasible one with the highest guaranteed secrecy rate
// returned (the secrecy rate when every eve is exact; with uncertainty disks every candidate is
// planned on the disks, robust planning):
//   kept   the old plan's remaining slots as they are (relay power scaled down until feasible if
//          the new picture breaks a causality chain), so a replan never ends below keeping it;
//   warm   `mode` started from them;
//   fresh  plan_relay(mode) from the usual starting plans (not for best, whose portfolio from
//          the old plan holds that already).
// Throws InputError for a bad shape or `kept`, and for the baselines (static, ferry).
// velocity_mps: as in remaining_scenario().
ReplanResult replan(const Scenario& mission, const Plan& old_plan, int kept, const PlannerOptions& options,
                    PlanMode mode, const ProgressCallback& progress = {},
                    const std::optional<Vec2>& velocity_mps = std::nullopt);

}  // namespace uav_relay_planner
