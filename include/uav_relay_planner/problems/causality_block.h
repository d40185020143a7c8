// Information causality as a linear running buffer, so the Jacobian has O(N) nonzeros:
//   beta[0] = 0,  beta[n] <= beta[n-1] + inflow[n-1] - outflow[n],  beta[n] >= 0,  n = 1..N-1
// is feasible exactly when sum_{i=2..n} R_x[i] <= sum_{i=1..n-1} R_r[i] for every n (paper's
// (P1a)/(P1b)). inflow/outflow are variables: each problem bounds them by the concave reception
// rate (hypograph) and the convex outflow rate (epigraph) in rows of their own, which keeps every
// nonlinear row local to one slot and the chain itself linear.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {

// inflow[n] / outflow[n]: variable index for slot n, or -1 where that rate is identically 0.
// start_buffer[n] (n = 0..N-1) is the initial guess for beta[n]. Returns the index of beta[1].
int add_causality_chain(nlp::Problem& problem, const std::string& name, const std::vector<int>& inflow,
                        const std::vector<int>& outflow, const std::vector<double>& start_buffer);

// True running buffer of a plan's rates, clipped at 0 (the start guess for beta).
std::vector<double> running_buffer(const std::vector<double>& inflow, const std::vector<double>& outflow);

}  // namespace uav_relay_planner
