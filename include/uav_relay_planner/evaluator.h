// The single judge of a plan: rates, secrecy rate, and the worst violation of every constraint.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// A plan is feasible when every scaled violation below is at most this.
constexpr double kFeasibilityTolerance = 1e-6;

// The worst violation of every constraint family (families/registry.h), in registry order. Each
// is scaled by its family's natural size (ConstraintFamily::scale(): V for the geometric families,
// N P for the budgets, P for non-negativity, max(kCausalityScaleFloor_bits_per_hz, relay reception so far in bits/Hz) for causality,
// families/family.h) so one tolerance fits all.
class Violations {
 public:
  Violations();  // every family at 0
  size_t size() const { return scaled_.size(); }
  double operator[](size_t family) const { return scaled_[family]; }
  double& operator[](size_t family) { return scaled_[family]; }
  // By family name ("mobility", "causality_eve", ...); throws std::out_of_range for an unknown name.
  double at(const std::string& family) const;
  double max() const;
  std::string worst() const;  // name of the largest family (the first one on a tie)

 private:
  std::vector<double> scaled_;
};

struct Evaluation {
  std::vector<double> rate_relay;      // R_r[n] [bits/s/Hz]
  std::vector<double> rate_bob;        // R_b[n]
  std::vector<double> rate_eve;        // max_k R_e,k[n]
  std::vector<std::vector<double>> rate_eve_each;  // [k][n]
  double secrecy_rate_bits_per_hz = 0.0;  // Rs = sum_n (R_b - max_k R_e,k)
  double avg_secrecy_rate_bps_hz = 0.0;   // Rs / N
  double secrecy_bits = 0.0;               // avg * bandwidth * T, 0 without bandwidth
  // The guarantee over the eves' uncertainty disks: in every slot each eve at its disk point
  // nearest the UAV (eve_disk.h). It holds for any eves in the disks, even moving ones, and equals
  // the nominal values above, number for number, when every radius is 0.
  std::vector<std::vector<double>> rate_eve_guaranteed_each;  // [k][n] worst-case R_e,k[n]
  std::vector<double> rate_eve_guaranteed;                    // max_k of those
  double guaranteed_secrecy_rate_bits_per_hz = 0.0;           // sum_n (R_b - max_k worst R_e,k)
  double avg_guaranteed_secrecy_rate_bps_hz = 0.0;            // the same / N
  Violations violations;
  // Physical measures of the families that define one (ConstraintFamily::measure_name()), in
  // registry order, 0 where none: e.g. the deepest no-fly incursion [m].
  std::vector<double> measures;
  double no_fly_violation_m = 0.0;       // deepest incursion into any zone [m], 0 when clear
  double max_violation = 0.0;
  bool feasible = false;
  // Propulsion (model/propulsion.h, scenario.vehicle.propulsion) over flown_path(): a move of
  // length d costs P(d / slot_s) * slot_s. Reporting only: it judges nothing. NaN, with a note, when
  // a move cannot be flown (a fixed wing slower than its min_speed_mps).
  std::vector<double> move_power_w;        // per move of flown_path() (scenario.moves() of them) [W]
  double propulsion_energy_j = 0.0;        // sum over the moves [J]
  double mean_propulsion_power_w = 0.0;    // energy / (moves * slot_s) [W]
  double peak_propulsion_power_w = 0.0;    // the largest move power [W]
  // Secret bits per Hz per joule: avg_secrecy_rate_bps_hz * horizon_s / propulsion_energy_j (times
  // the bandwidth, secrecy bits per joule). NaN when the energy is NaN or 0.
  double secrecy_bits_per_hz_per_joule = 0.0;
  // The same with the guaranteed rate (avg_guaranteed_secrecy_rate_bps_hz): what objective
  // secrecy_energy_efficiency maximises; equal to the above when every eve radius is 0.
  double guaranteed_secrecy_bits_per_hz_per_joule = 0.0;
  std::string propulsion_note;             // empty when the energy is defined; else why not
  // The first non-finite value of the plan, e.g. "plan.relay_power_w[3]" (a failed solve's NaN);
  // empty when every value is finite. A non-finite plan is infeasible (max_violation infinite)
  // and nothing else is computed from it: its rates are 0, its energy NaN.
  std::string non_finite;
  // Why the plan is infeasible: the non-finite field, else the worst family's name.
  std::string infeasibility() const;
};

// The secrecy rate sum of a plan with the eves fixed at `eve_positions` (one per scenario eve):
// what an eve that stays at one point sees. Used for the fixed-position worst case and Monte Carlo.
double secrecy_rate_at(const Scenario& scenario, const Plan& plan, const std::vector<Vec3>& eve_positions);

// Throws InputError if the plan's shape does not match the scenario. A non-finite value is no
// error here (a solver may hand one over): it is reported in Evaluation::non_finite.
Evaluation evaluate(const Scenario& scenario, const Plan& plan);

// For plans from outside (a user's plan file, a warm start, an old plan to replan): throws
// InputError naming the field, "plan.x_m: must have N = 3 entries (got 2)" or
// "plan.relay_power_w[1]: must be finite".
void validate(const Scenario& scenario, const Plan& plan);

// The path the UAV flies: the fixed start (if any), every slot, the fixed end (if any); N+1 points
// joined by scenario.moves() straight flights. The no-fly check covers all of them.
std::vector<Vec2> flown_path(const Scenario& scenario, const Plan& plan);

}  // namespace uav_relay_planner
