// The single judge of a plan: rates, secrecy rate, and the worst violation of every constraint.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/plan.h"
#include "uav_relay_planner/scenario.h"

namespace uav_relay_planner {

// A plan is feasible when every scaled violation below is at most this.
constexpr double kFeasibilityTolerance = 1e-6;

// Causality is scaled by max(kCausalityScaleFloor_bits_per_hz, total relay reception): what the
// relay forwards to Bob (and leaks to any eve) may exceed, at any slot, what it has received so
// far by at most kFeasibilityTolerance * max(1e-6, received) bits/Hz, i.e. a relative 1e-6, and
// never more than 1e-12 bits/Hz when the relay received (almost) nothing. So a feasible plan's
// secrecy never exceeds the relay's reception beyond that.
constexpr double kCausalityScaleFloor_bits_per_hz = 1e-6;

// Each violation is scaled by its constraint's natural size so one tolerance fits all:
// mobility/start/end/no_fly/flight_area by V, budgets by N*P, nonnegativity by P, causality by
// max(kCausalityScaleFloor_bits_per_hz, total relay reception in bits/Hz).
struct Violations {
  double mobility = 0.0;       // max (|q[n+1]-q[n]| - V)+ / V
  double start = 0.0;          // (|q[0]-q0| - V)+ / V, 0 when free
  double end = 0.0;            // (|qF-q[N-1]| - V)+ / V, 0 when free
  double source_budget = 0.0;  // (sum ps - N Ps)+ / (N Ps)
  double relay_budget = 0.0;   // (sum pr - N Pr)+ / (N Pr)
  double nonnegativity = 0.0;  // max(-p)+ / P, also counts ps[N-1] != 0 and pr[0] != 0
  double causality_bob = 0.0;  // max_n (sum Rb - sum Rr)+ / scale
  double causality_eve = 0.0;  // max_k,n (sum Re_k - sum Rr)+ / scale
  double no_fly = 0.0;         // deepest incursion into a zone (inflated by clearance) / V,
                               // over the slots and the straight flights start->q1..qN->end
  double flight_area = 0.0;    // farthest excursion out of the flight area / V
  double max() const;
  std::string worst() const;   // name of the largest family, e.g. "causality_eve"
};

struct Evaluation {
  std::vector<double> rate_relay;      // R_r[n] [bits/s/Hz]
  std::vector<double> rate_bob;        // R_b[n]
  std::vector<double> rate_eve;        // max_k R_e,k[n]
  std::vector<std::vector<double>> rate_eve_each;  // [k][n]
  double secrecy_rate_bits_per_hz = 0.0;  // Rs = sum_n (R_b - max_k R_e,k)
  double avg_secrecy_rate_bps_hz = 0.0;   // Rs / N
  double secrecy_bits = 0.0;               // avg * bandwidth * T, 0 without bandwidth
  Violations violations;
  double no_fly_violation_m = 0.0;       // deepest incursion into any zone [m], 0 when clear
  double max_violation = 0.0;
  bool feasible = false;
};

// Throws InputError if the plan's shape does not match the scenario or holds non-finite values.
Evaluation evaluate(const Scenario& scenario, const Plan& plan);

// The path the UAV flies: the fixed start (if any), every slot, the fixed end (if any); N+1 points
// joined by scenario.moves() straight flights. The no-fly check covers all of them.
std::vector<Vec2> flown_path(const Scenario& scenario, const Plan& plan);

}  // namespace uav_relay_planner
