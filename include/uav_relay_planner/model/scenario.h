// The problem instance: ground nodes, UAV limits, power budgets, channel. ROS-free.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/model/initial_state.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/no_fly_zone.h"
#include "uav_relay_planner/model/objective.h"
#include "uav_relay_planner/model/vehicle_profile.h"

namespace uav_relay_planner {

using Vec3 = Eigen::Vector3d;

// Largest number of slots we accept: T = 2000 s at 0.1 s.
constexpr int kMaxSlots = 20000;
// Largest number of eavesdroppers we accept.
constexpr int kMaxEves = 16;
// Largest eve uncertainty radius we accept [m] (a disk wider than any mission is not an estimate).
constexpr double kMaxEveUncertainty_m = 1e5;

// Most samples the flight reference may have (horizon_s * vehicle.setpoint_rate_hz, about 100 MB
// of reference.csv).
constexpr double kMaxReferenceSamples = 5e5;

// Least average budget a resumed horizon keeps, as a fraction of the mission's (scenario.cpp).
constexpr double kMinRemainingBudgetFraction = 1e-9;

struct Scenario {
  Vec3 alice{0.0, 0.0, 0.0};             // source position [m]
  Vec3 bob{2000.0, 0.0, 0.0};            // legitimate receiver position [m]
  std::vector<Vec3> eves{{1000.0, 100.0, 0.0}};  // eavesdropper positions [m], at least one
  // Per eve, the radius r of the horizontal disk around eves[k] (at its height) the eve may be
  // anywhere in [m]; empty = every eve exactly known (r = 0), else one entry per eve.
  std::vector<double> eve_uncertainty_m;
  double altitude_m = 100.0;             // fixed UAV flight altitude H [m]
  double horizon_s = 100.0;              // mission length T [s]
  double slot_s = 0.5;                   // slot length dt [s]; N = round(T/dt)
  double max_speed_mps = 50.0;           // Vmax [m/s]
  std::optional<Vec2> start = Vec2(200.0, -100.0);  // initial point (x0,y0); empty = free
  std::optional<Vec2> end = Vec2(1800.0, -100.0);   // final point (xF,yF); empty = free
  double source_power_dbm = 10.0;        // average source power budget Ps [dBm]
  double relay_power_dbm = 10.0;         // average relay power budget Pr [dBm]
  double ref_snr_db = 80.0;              // beta0/sigma^2 at 1 m, power in W [dB]
  std::optional<double> bandwidth_hz;    // optional, only to report bits
  std::vector<NoFlyZone> no_fly_zones;   // airspace the UAV must not enter; none by default
  std::optional<FlightArea> flight_area;  // rectangle the UAV must stay in; empty = anywhere
  std::optional<double> max_accel_mps2;  // bound on |q[n+1] - 2 q[n] + q[n-1]| / slot_s^2 over the
                                         // flown path [m/s^2]; empty = none (families/accel.cpp)
  std::optional<double> max_energy_j;    // battery budget for the propulsion energy of the flown path
                                         // [J]; empty = none (families/energy.cpp)
  std::optional<double> energy_reserve_j;  // part of max_energy_j kept unused [J]; empty = 0
  Objective objective = Objective::kSecrecyRate;  // what the plan maximises (model/objective.h)
  double clearance_m = 0.0;              // margin kept from every no-fly zone [m]
  std::optional<InitialState> initial_state;  // mission under way (replanning); empty = a fresh start
  VehicleProfile vehicle;                // start / end velocity, yaw and climb limits, setpoint rate

  int slots() const;                     // N
  double step_m() const { return max_speed_mps * slot_s; }  // V: max move per slot [m]
  // Straight flights of a plan: N-1 between slots, plus one from a fixed start and one to a fixed end.
  int moves() const { return slots() - 1 + (start ? 1 : 0) + (end ? 1 : 0); }
  double ref_snr() const;                // g0 (linear)
  // Average power the horizon's slots may use [W]: Ps (Pr) itself, or with an initial state what
  // the mission's budget Ps * (elapsed_s + horizon_s) leaves after the energy spent, per second.
  double source_budget_w() const;
  double relay_budget_w() const;
  // Slots of the whole mission: N, or with an initial state the flown ones too. The budget
  // violations are scaled by the mission's budget, so a resumed horizon's equal the whole's.
  double mission_slots() const {
    return initial_state ? (initial_state->elapsed_s + horizon_s) / slot_s : static_cast<double>(slots());
  }
  // First slot the relay may send in: 0 when it carries a buffer in, else 1 (paper: nothing to forward).
  int first_relay_slot() const { return initial_state ? 0 : 1; }
  double eve_radius_m(size_t k) const { return k < eve_uncertainty_m.size() ? eve_uncertainty_m[k] : 0.0; }
  bool has_eve_uncertainty() const;      // some eve has r > 0
  // The velocity the UAV has at a fixed start [m/s]: the carried one of a mission under way, else
  // the profile's (at rest by default).
  Vec2 start_velocity_mps() const { return initial_state ? initial_state->velocity_mps : vehicle.start_velocity_mps; }
  // The energy the flown path may use: max_energy_j - energy_reserve_j, less what a mission under
  // way already used (initial_state->propulsion_energy_j) [J]; +inf without a budget.
  double usable_energy_j() const;
  bool has_airspace_limits() const { return !no_fly_zones.empty() || flight_area.has_value(); }
};

// Throws InputError naming the first broken rule (ranges, slot cap, reachability, ...): validate_scene(),
// then fixed endpoints must lie in the flight area and outside every inflated zone.
void validate(const Scenario& scenario);
// Everything validate() checks except where the fixed endpoints lie, which depends on the mode
// (static and ferry ignore the endpoints): the loaders check this, plan_relay() the rest.
void validate_scene(const Scenario& scenario);
// The constraint families' own keys (e.g. max_accel_mps2): validate_scene() calls it. Defined by
// the family registry (families/registry.cpp), which asks every family to check its keys.
void validate_family_keys(const Scenario& scenario);
// The no-fly zones, clearance and flight area part of validate_scene().
void validate_airspace(const Scenario& scenario);

// The initial_state part of validate(): a fixed start, finite values, buffers within what the
// relay received, one eve information per eve, budget left for the horizon.
void validate_initial_state(const Scenario& scenario);

// True when p is inside the flight area (if any) and at least margin_m outside every zone
// inflated by clearance_m.
bool point_clear(const Scenario& scenario, const Vec2& p, double margin_m = 0.0);

double dbm_to_w(double dbm);

}  // namespace uav_relay_planner
