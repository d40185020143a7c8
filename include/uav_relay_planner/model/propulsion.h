// Propulsion power of the UAV in straight level flight at constant speed, and the energy of a flown
// path. Reported for every plan; a rotary wing's energy can be budgeted (families/energy.cpp) or
// priced (objective secrecy_energy_efficiency); a fixed wing's min_speed_mps is a constraint
// (families/min_speed.cpp). ROS-free.
//
// Rotary wing: Y. Zeng, J. Xu, R. Zhang, "Energy Minimization for Wireless Communication with
// Rotary-Wing UAV", IEEE TWC 18(4), 2019, eq. (12), defaults from its Table I:
//   P(V) = P0 (1 + 3 V^2 / U_tip^2) + Pi (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2)
//          + (1/2) d0 rho s A V^3,
//   P0 = (delta / 8) rho s A Omega^3 R^3, Pi = (1 + k) W^(3/2) / sqrt(2 rho A),
//   v0 = sqrt(W / (2 rho A)), U_tip = Omega R.
// U_tip is derived (Omega R), not a parameter of its own: the paper defines it so, and its Table I
// values (300 rad/s * 0.4 m = 120 m/s) agree; a separate key could only contradict the other two.
// With the defaults P0 = 79.86 W, Pi = 88.63 W, v0 = 4.03 m/s: hover 168.48 W, least power
// 125.99 W at 10.21 m/s, most range (least P / V) at 18.29 m/s, 1284 W at 50 m/s.
//
// Fixed wing: Y. Zeng, R. Zhang, "Energy-Efficient UAV Communication With Trajectory
// Optimization", IEEE TWC 16(6), 2017: P(V) = c1 V^3 + c2 / V (level flight, no acceleration
// term: the paper's kinetic-energy term cancels over a path that starts and ends at the same
// speed, and a plan's speed changes are reported, not priced: the acceleration term is left out).
// It cannot hover: P -> inf as V -> 0, and the model holds only above a stall speed,
// `min_speed_mps`, which the planner enforces on every move (families/min_speed.cpp; starting plans
// loiter instead of hovering, starts/keep_moving.h). A path with a move slower than it (an
// infeasible plan) has no energy (NaN, null in JSON) and a note saying which move.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace uav_relay_planner {

enum class PropulsionKind {
  kRotaryWing,  // Zeng, Xu, Zhang 2019 (the default)
  kFixedWing,   // Zeng, Zhang 2017
};

const char* propulsion_name(PropulsionKind kind);  // "rotary_wing" | "fixed_wing"
// Throws InputError naming `field` for a name other than rotary_wing, fixed_wing.
PropulsionKind parse_propulsion(const std::string& name, const std::string& field);

// Zeng, Xu, Zhang 2019, Table I.
struct RotaryWingParams {
  double weight_n = 20.0;                      // W, aircraft weight [N]
  double air_density_kg_m3 = 1.225;            // rho [kg/m^3]
  double rotor_radius_m = 0.4;                 // R [m]
  double rotor_disc_area_m2 = 0.503;           // A [m^2] (pi R^2 = 0.503 for one 0.4 m rotor)
  double blade_angular_velocity_radps = 300.0; // Omega [rad/s]
  double rotor_solidity = 0.05;                // s, blade area / disc area [-]
  double fuselage_drag_ratio = 0.6;            // d0 [-]
  double profile_drag_coefficient = 0.012;     // delta [-]
  double induced_power_correction = 0.1;       // k, incremental correction to induced power [-]

  double tip_speed_mps() const;         // U_tip = Omega R [m/s]
  double blade_profile_power_w() const; // P0 [W]
  double induced_power_w() const;       // Pi [W]
  double hover_induced_velocity_mps() const;  // v0, mean rotor induced velocity in hover [m/s]

  bool operator==(const RotaryWingParams& o) const {
    return weight_n == o.weight_n && air_density_kg_m3 == o.air_density_kg_m3 && rotor_radius_m == o.rotor_radius_m &&
           rotor_disc_area_m2 == o.rotor_disc_area_m2 && blade_angular_velocity_radps == o.blade_angular_velocity_radps &&
           rotor_solidity == o.rotor_solidity && fuselage_drag_ratio == o.fuselage_drag_ratio &&
           profile_drag_coefficient == o.profile_drag_coefficient &&
           induced_power_correction == o.induced_power_correction;
  }
};

// Zeng, Zhang 2017, Sec. II (c1 = rho C_D0 S / 2, c2 = 2 W^2 / ((pi e A_R) rho S), SI units).
struct FixedWingParams {
  double c1_kg_per_m = 9.26e-4;       // parasitic term: P = c1 V^3 [kg/m]
  double c2_kg_m3_per_s4 = 2250.0;    // induced term: P = c2 / V [kg m^3 / s^4]
  double min_speed_mps = 3.0;         // stall speed: every move is at least this fast (families/min_speed.cpp) [m/s]

  bool operator==(const FixedWingParams& o) const {
    return c1_kg_per_m == o.c1_kg_per_m && c2_kg_m3_per_s4 == o.c2_kg_m3_per_s4 && min_speed_mps == o.min_speed_mps;
  }
};

double power_w(const RotaryWingParams& p, double speed_mps);
double dpower_dspeed(const RotaryWingParams& p, double speed_mps);  // [W / (m/s)], analytic
double power_w(const FixedWingParams& p, double speed_mps);         // +inf at 0 (and below: |V|)
double dpower_dspeed(const FixedWingParams& p, double speed_mps);

// The vehicle's propulsion: which model, and the parameters of both (only `kind`'s are used).
struct PropulsionModel {
  PropulsionKind kind = PropulsionKind::kRotaryWing;
  RotaryWingParams rotary_wing;
  FixedWingParams fixed_wing;

  double power_w(double speed_mps) const;        // [W] at a constant level speed >= 0
  double dpower_dspeed(double speed_mps) const;  // [W / (m/s)]
  double hover_power_w() const;                  // P(0); +inf for a fixed wing
  // The slowest speed the model holds: 0 for a rotary wing, min_speed_mps for a fixed wing.
  double slowest_speed_mps() const;
  // argmin P(V) and argmin P(V) / V (the most distance per joule) over [slowest_speed_mps(), a
  // speed far above either], by a coarse scan then golden-section search (to about 1e-9 m/s).
  double min_power_speed_mps() const;
  double max_range_speed_mps() const;

  bool operator==(const PropulsionModel& o) const {
    return kind == o.kind && rotary_wing == o.rotary_wing && fixed_wing == o.fixed_wing;
  }
};

// Throws InputError naming the field and the rule: "<prefix>rotary_wing.air_density_kg_m3: ...".
void validate(const RotaryWingParams& p, const std::string& prefix = "vehicle.");
void validate(const FixedWingParams& p, const std::string& prefix = "vehicle.");
void validate(const PropulsionModel& m, const std::string& prefix = "vehicle.");

// The energy of flying a path of straight moves, each in one slot of slot_s seconds: a move of
// length d costs P(d / slot_s) * slot_s.
struct PathEnergy {
  std::vector<double> move_power_w;  // per move (path point i to i+1), NaN where the model fails
  double energy_j = 0.0;             // sum of move_power_w * slot_s; NaN when a move cannot be flown
  double mean_power_w = 0.0;         // energy_j / (moves * slot_s); NaN likewise, 0 with no move
  double peak_power_w = 0.0;         // largest move power; NaN likewise, 0 with no move
  // Empty when every move is defined; else why not ("fixed wing cannot hover: move 3 at 0 m/s
  // is slower than vehicle.fixed_wing.min_speed_mps 3 m/s").
  std::string note;
  bool defined() const { return note.empty(); }
};

PathEnergy path_energy(const PropulsionModel& model, const std::vector<Eigen::Vector2d>& path, double slot_s);

}  // namespace uav_relay_planner
