#include "uav_relay_planner/families/registry.h"

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// One function per family file.
const ConstraintFamily& mobility_family();
const ConstraintFamily& start_family();
const ConstraintFamily& end_family();
const ConstraintFamily& source_budget_family();
const ConstraintFamily& relay_budget_family();
const ConstraintFamily& nonnegativity_family();
const ConstraintFamily& causality_bob_family();
const ConstraintFamily& causality_eve_family();
const ConstraintFamily& no_fly_family();
const ConstraintFamily& flight_area_family();
const ConstraintFamily& accel_family();
const ConstraintFamily& energy_family();
const ConstraintFamily& min_speed_family();

const std::vector<const ConstraintFamily*>& families() {
  static const std::vector<const ConstraintFamily*> list = {
      &mobility_family(),      &start_family(),          &end_family(),
      &source_budget_family(), &relay_budget_family(),   &nonnegativity_family(),
      &causality_bob_family(), &causality_eve_family(), &no_fly_family(),
      &flight_area_family(),   &accel_family(),          &energy_family(),
      &min_speed_family(),
  };
  return list;
}

int family_index(const std::string& name) {
  const auto& list = families();
  for (size_t i = 0; i < list.size(); ++i)
    if (name == list[i]->name()) return static_cast<int>(i);
  return -1;
}

void add_family_rows(const RowContext& context) {
  for (RowPhase phase : {RowPhase::kPositions, RowPhase::kPowers})
    for (const ConstraintFamily* family : families())
      if (family->phase() == phase) family->add_rows(context);
}

// Declared in model/scenario.h: validate() asks every family for its own keys.
void validate_family_keys(const Scenario& scenario) {
  for (const ConstraintFamily* family : families()) family->validate(scenario);
}

}  // namespace uav_relay_planner
