// Information causality as a linear running buffer, so the Jacobian has O(N) nonzeros:
//   beta[0] = 0,  beta[n] <= beta[n-1] + inflow[n-1] - outflow[n],  beta[n] >= 0,  n = 1..N-1
// is feasible exactly when sum_{i=2..n} R_x[i] <= sum_{i=1..n-1} R_r[i] for every n (paper's
// (P1a)/(P1b)). The inflow is a concave expression written into each row (a free rate variable
// in its place has a zero KKT diagonal, and MUMPS then delays pivots along the whole chain:
// seconds per solve); the outflow is a variable bounded below by the convex receiver rate in a
// row of its own.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/problems/blocks.h"

namespace uav_relay_planner {

// With a carried headroom h (a mission under way, initial_state.h) the chain starts from it
// instead of from zero, and slot 0 may send too: beta[0] <= h - outflow[0].
struct ChainStart {
  bool carried = false;   // false: beta[0] = 0 and slot 0 sends nothing (a fresh mission)
  double headroom = 0.0;  // h [bits/Hz] when carried
};
// Bob's and eve k's chain start in `scenario`.
ChainStart bob_chain_start(const Scenario& scenario);
ChainStart eve_chain_start(const Scenario& scenario, size_t k);

// inflow[n]: the relay's reception rate in slot n (concave); outflow[n]: variable index of the
// receiver's rate in slot n, or -1 where it is identically 0. start_buffer[n] (n = 0..N-1) is the
// initial guess for beta[n]. Returns the index of the first buffer variable.
int add_causality_chain(nlp::Problem& problem, const std::string& name, const std::vector<Expression>& inflow,
                        const std::vector<int>& outflow, const std::vector<double>& start_buffer,
                        const ChainStart& chain_start = {});

// True running buffer of a plan's rates, clipped at 0 (the start guess for beta).
std::vector<double> running_buffer(const std::vector<double>& inflow, const std::vector<double>& outflow,
                                   const ChainStart& chain_start = {});

}  // namespace uav_relay_planner
