// Typed variable sets shared by every subproblem: where a slot's variable is, how it starts, how a
// solution is written back into a plan. A subproblem adds the sets it optimises over; a constraint
// family or a block finds its variables through them, never through raw offsets.
#pragma once

#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {

constexpr double kMetresPerUnit = 1000.0;  // positions enter every NLP in km

// Slots where a transmitter may send; empty = every active slot (used by data ferrying, where
// nothing is sent while the UAV flies between the hover points).
struct PowerMask {
  std::vector<bool> source_may_send;  // per slot, size N or empty
  std::vector<bool> relay_may_send;   // per slot, size N or empty
};

// UAV positions x[n], y[n] in km, n = 0..N-1, started at the current plan. Each slot gets the box
// it can reach from the fixed endpoints (implied by mobility, so the feasible set is unchanged),
// or the nodes' bounding box widened by the whole flight when both ends are free: this keeps
// interior-point iterates from wandering kilometres away. (The flight_area family clips the boxes.)
class PositionSet {
 public:
  PositionSet() = default;
  static PositionSet add(nlp::Problem& problem, const Scenario& scenario, const Plan& current);
  int slots() const { return slots_; }
  int x(int n) const { return x_ + n; }
  int y(int n) const { return y_ + n; }
  // The plan's positions replaced by those in the solution.
  void write_to(const std::vector<double>& solution, Plan& plan) const;

 private:
  int x_ = -1, y_ = -1, slots_ = 0;
};

// One transmitter's power per slot in budget units u = p / P over its active slots (the source
// sends in slots 0..N-2, the relay in 1..N-1: the other slot is silent by construction). Bounds
// [0, N] (no slot can use more than the whole budget), 0 where the mask forbids sending.
class PowerSet {
 public:
  enum class Transmitter { kSource, kRelay };
  PowerSet() = default;
  // `may_send` is the mask for this transmitter (empty = every active slot).
  static PowerSet add(nlp::Problem& problem, const Scenario& scenario, const Plan& current, Transmitter who,
                      const std::vector<bool>& may_send = {});
  int first_slot() const { return first_slot_; }    // 0 (source) or 1 (relay)
  int end_slot() const { return first_slot_ + count_; }  // one past the last active slot
  int count() const { return count_; }
  int first_index() const { return first_; }
  int index(int n) const { return first_ + n - first_slot_; }  // valid for first_slot() <= n < end_slot()
  double budget_w() const { return budget_w_; }
  // Writes p[n] = max(0, u[n]) P into the plan's schedule for this transmitter (0 elsewhere).
  void write_to(const std::vector<double>& solution, Plan& plan) const;

 private:
  Transmitter who_ = Transmitter::kSource;
  int first_ = -1, first_slot_ = 0, count_ = 0;
  double budget_w_ = 0.0;
};

}  // namespace uav_relay_planner
