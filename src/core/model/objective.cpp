#include "uav_relay_planner/model/objective.h"

#include "uav_relay_planner/model/input_error.h"

namespace uav_relay_planner {

const char* objective_name(Objective objective) {
  switch (objective) {
    case Objective::kSecrecyRate: return "secrecy_rate";
    case Objective::kSecrecyEnergyEfficiency: return "secrecy_energy_efficiency";
  }
  return "unknown";
}

Objective parse_objective(const std::string& name, const std::string& field) {
  for (Objective o : {Objective::kSecrecyRate, Objective::kSecrecyEnergyEfficiency})
    if (name == objective_name(o)) return o;
  throw InputError(field, "must be secrecy_rate or secrecy_energy_efficiency (got '" + name + "')");
}

}  // namespace uav_relay_planner
