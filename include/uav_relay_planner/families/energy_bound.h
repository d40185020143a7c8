// The propulsion energy of the flown path as convex terms on a subproblem's positions: an upper
// bound on E that is exact at the current plan. Used by the battery budget (families/energy.cpp:
// E <= usable) and by the secrecy-energy-efficiency objective (modes/energy_efficiency.h: a
// -q E term in the trajectory SCP's objective). Rotary wing only.
//
// Zeng, Xu, Zhang 2019, Sec. III: with V_k = |d_k| / slot_s,
//   P(V) = P0 + 3 P0 V^2 / U_tip^2 + Pi y + c V^3,  c = d0 rho s A / 2,
// where the induced factor y_k >= 0 is a slack with y_k^-2 <= y_k^2 + V_k^2 / v0^2 (equality is the
// exact model; a larger y only costs more). The blade-profile and parasite terms are convex in the
// positions, Pi y_k is linear, and the slack row's right side (convex in y and d) is replaced by its
// first-order lower bound at the current plan: 2 y_l y - y_l^2 + (2 d_l.d - |d_l|^2) / (v0 slot_s)^2.
// That is a convex restriction, exact at the current plan (y = y_l there): every point the rows
// allow has a true energy at most the bound, and the current plan's bound is its true energy.
#pragma once

#include <string>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/variables/variable_sets.h"

namespace uav_relay_planner {

// sum(terms) + constant >= E / scale at every point the slack rows allow, with equality at the
// current plan (slacks at their start). `terms` are convex (a row's terms, no bounds set).
struct EnergyBound {
  nlp::Row terms;
  double constant = 0.0;
  int moves = 0;  // 0: no move to price (terms empty)
};

// y(V) = sqrt(sqrt(1 + x^2) - x), x = V^2 / (2 v0^2), written without cancellation: the exact
// induced factor at speed V.
double induced_slack(double speed_mps, double v0_mps);

// Adds one induced-factor slack per move (variable block `name`) and its row (constraint block
// `name`) to `problem`, linearised at `current`; returns the energy terms divided by `scale` [J].
// Requires a rotary-wing scenario.vehicle.propulsion.
EnergyBound add_energy_bound(nlp::Problem& problem, const Scenario& scenario, const Plan& current,
                             const PositionSet& positions, double scale, const std::string& name);

}  // namespace uav_relay_planner
