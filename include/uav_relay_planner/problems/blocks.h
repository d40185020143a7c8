// Blocks more than one subproblem builds from: the receiver-rate bound, the max-over-eves
// epigraph of the objective, and (causality_block.h) the causality chain. Each is written once.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {

// sum(terms) + constant.
struct Expression {
  std::vector<nlp::Term> terms;
  double constant = 0.0;
};

// Receiver-rate bound: a new variable v >= 0 (started at `start`) with one row
//   sum(rate) - v <= upper      (upper = minus the rate's constant part),
// i.e. v bounds the (convex or linearised) rate from above. Returns v's index.
int add_rate_bound(nlp::Problem& problem, const std::string& name, std::vector<nlp::Term> rate, double upper,
                   double start);

// One eavesdropper's rate in a slot as `coef * v <= bound + t` rows need it: coef * var - upper is
// the rate (upper = minus its constant part); `start` is its value at the start point.
struct EveRate {
  int var = -1;
  double coef = 1.0;
  double upper = 0.0;
  double start = 0.0;
};

// Subtracts weight * max_k rate_k of one slot from the objective: with one eavesdropper the rate
// itself (-weight * coef * var), else an epigraph variable t >= every rate_k (rows
// coef_k v_k - t <= upper_k in the block "eve_max", which the caller opens) started at the
// largest start value. Returns t's index, or -1 with one eavesdropper.
int add_eve_max(nlp::Problem& problem, double weight, const std::vector<EveRate>& eves);

}  // namespace uav_relay_planner
