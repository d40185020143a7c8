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

// Scale at slot n: what the relay has received before slot n, in bits/Hz, with an absolute floor
// (family.h): a relay that received almost nothing may forward almost nothing, not a fixed 1e-6
// bits/Hz. Scaling by the reception so far (issue 20, item 9), not by the whole mission's, keeps an
// early excess from hiding behind what arrives later: 1e-5 bits/Hz too many in slot 2 is not a
// relative 1e-7 of a mission that will receive 100 bits/Hz. A carried state's reception counts too,
// so a resumed horizon's violations equal those of the whole mission's chains (replan/splice.h).
double received_before_horizon(const EvalContext& c) {
  return c.scenario.initial_state ? c.scenario.initial_state->relay_received_bits_per_hz : 0.0;
}

// Worst scaled excess of the cumulative outflow over the relay's cumulative reception plus the
// headroom carried in (model/initial_state.h). The outflow counts from the first slot the relay
// may send in; a fresh mission's slot 0 is the nonnegativity family's.
double causality_violation(const Scenario& s, const std::vector<double>& rate_relay, const std::vector<double>& rate_out,
                           double headroom, double received_before) {
  double received = headroom, so_far = received_before, sent = 0.0, worst = 0.0;
  for (size_t n = s.first_relay_slot(); n < rate_out.size(); ++n) {
    if (n > 0) {
      received += rate_relay[n - 1];
      so_far += rate_relay[n - 1];
    }
    sent += rate_out[n];
    worst = std::max(worst, positive_part(sent - received) / std::max(kCausalityScaleFloor_bits_per_hz, so_far));
  }
  return worst;
}

class CausalityBob final : public ConstraintFamily {
 public:
  const char* name() const override { return "causality_bob"; }
  const char* scale() const override { return "max(1e-6, relay reception so far in bits/Hz)"; }
  // max_n (sum Rb - sum Rr)+ / scale
  double violation(const EvalContext& c, double*) const override {
    const InitialState* st = c.scenario.initial_state ? &*c.scenario.initial_state : nullptr;
    return causality_violation(c.scenario, c.rate_relay, c.rate_bob, st ? st->bob_headroom_bits_per_hz() : 0.0,
                               received_before_horizon(c));
  }
};

class CausalityEve final : public ConstraintFamily {
 public:
  const char* name() const override { return "causality_eve"; }
  const char* scale() const override { return "max(1e-6, relay reception so far in bits/Hz)"; }
  // max_k,n (sum Re_k - sum Rr)+ / scale
  double violation(const EvalContext& c, double*) const override {
    const double received_before = received_before_horizon(c);
    double worst = 0.0;
    const InitialState* st = c.scenario.initial_state ? &*c.scenario.initial_state : nullptr;
    for (size_t k = 0; k < c.rate_eve_each.size(); ++k) {
      const double headroom = st ? st->eve_headroom_bits_per_hz(k) : 0.0;
      worst = std::max(worst, causality_violation(c.scenario, c.rate_relay, c.rate_eve_each[k], headroom, received_before));
    }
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
