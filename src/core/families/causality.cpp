// Information causality (paper (P1a), (P1b)): what a receiver has got by slot n is at most what the
// relay has received before slot n, for Bob and for each eavesdropper. In the subproblems these
// are the causality chains (problems/causality_block.h), which each subproblem builds on its own
// rate variables, so the family adds no rows through the registry.
#include "uav_relay_planner/families/family.h"

#include <algorithm>

#include "common.h"

namespace uav_relay_planner {
namespace {

using families_detail::positive_part;

// Scale: the relay's total reception in bits/Hz, with an absolute floor (family.h): a relay that
// received almost nothing may forward almost nothing, not a fixed 1e-6 bits/Hz.
double causality_scale(const EvalContext& c) {
  double received_total = 0.0;
  for (int n = 0; n + 1 < c.plan.slots(); ++n) received_total += c.rate_relay[n];
  return std::max(kCausalityScaleFloor_bits_per_hz, received_total);
}

// Worst scaled excess of the cumulative outflow over the relay's cumulative reception.
double causality_violation(const std::vector<double>& rate_relay, const std::vector<double>& rate_out, double scale) {
  double received = 0.0, sent = 0.0, worst = 0.0;
  for (size_t n = 1; n < rate_out.size(); ++n) {
    received += rate_relay[n - 1];
    sent += rate_out[n];
    worst = std::max(worst, sent - received);
  }
  return positive_part(worst) / scale;
}

class CausalityBob final : public ConstraintFamily {
 public:
  const char* name() const override { return "causality_bob"; }
  const char* scale() const override { return "max(1e-6, relay reception in bits/Hz)"; }
  // max_n (sum Rb - sum Rr)+ / scale
  double violation(const EvalContext& c, double*) const override {
    return causality_violation(c.rate_relay, c.rate_bob, causality_scale(c));
  }
};

class CausalityEve final : public ConstraintFamily {
 public:
  const char* name() const override { return "causality_eve"; }
  const char* scale() const override { return "max(1e-6, relay reception in bits/Hz)"; }
  // max_k,n (sum Re_k - sum Rr)+ / scale
  double violation(const EvalContext& c, double*) const override {
    const double scale = causality_scale(c);
    double worst = 0.0;
    for (const auto& eve_rates : c.rate_eve_each) worst = std::max(worst, causality_violation(c.rate_relay, eve_rates, scale));
    return worst;
  }
};

}  // namespace

const ConstraintFamily& causality_bob_family() {
  static const CausalityBob family;
  return family;
}

const ConstraintFamily& causality_eve_family() {
  static const CausalityEve family;
  return family;
}

}  // namespace uav_relay_planner
