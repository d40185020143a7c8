// What a plan maximises (scenario key `objective`): the secrecy rate (the paper's, the default) or
// the secrecy energy efficiency, secret bits per Hz per joule of propulsion energy
// (Evaluation::guaranteed_secrecy_bits_per_hz_per_joule; times bandwidth_hz, secret bits per J),
// planned by Dinkelbach's method (modes/energy_efficiency.h). ROS-free.
#pragma once

#include <string>

namespace uav_relay_planner {

enum class Objective {
  kSecrecyRate,              // "secrecy_rate"
  kSecrecyEnergyEfficiency,  // "secrecy_energy_efficiency"
};

const char* objective_name(Objective objective);
// Throws InputError naming `field` and the valid names for any other name.
Objective parse_objective(const std::string& name, const std::string& field = "objective");

}  // namespace uav_relay_planner
