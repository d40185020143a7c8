// Information causality as a running buffer, so the Jacobian has O(N) nonzeros:
//   beta[0] = 0,  beta[n] <= beta[n-1] + inflow(n-1) - outflow(n),  beta[n] >= 0,  n = 1..N-1
// is feasible exactly when sum_{i=2..n} R_x[i] <= sum_{i=1..n-1} R_r[i] for every n (paper's
// (P1a)/(P1b)); inflow must be concave and outflow convex for the row to be convex.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {

// Appends to `row` the terms of -inflow(slot) + outflow(slot+1) for the given 0-based slot, and
// returns the constant part that moves to the row's upper bound (inflow constant - outflow constant).
using ChainTerms = std::function<double(int slot, nlp::Row& row)>;

struct CausalityChain {
  int buffer_offset = 0;  // variable index of beta[1]; beta[n] = buffer_offset + n - 1
};

// `start_buffer[n]` (n = 0..N-1) is the initial guess for beta[n].
CausalityChain add_causality_chain(nlp::Problem& problem, const std::string& name, int slots,
                                   const ChainTerms& terms, const std::vector<double>& start_buffer);

// True running buffer of a plan's rates, clipped at 0 (the start guess for beta).
std::vector<double> running_buffer(const std::vector<double>& inflow, const std::vector<double>& outflow);

}  // namespace uav_relay_planner
