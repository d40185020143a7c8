// Private helpers of the family files (not installed).
#pragma once

#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace families_detail {

inline double positive_part(double v) { return v > 0.0 ? v : 0.0; }

// The flown path (fixed start, q[0..N-1], fixed end) as the points a row family walks: point -1
// is the fixed start, `slots` the fixed end, any other a slot, whose variables the rows constrain.
struct FlownPoints {
  const Scenario& scenario;
  const Plan& current;
  int slots;
  std::vector<int> points;

  FlownPoints(const Scenario& s, const Plan& plan) : scenario(s), current(plan), slots(plan.slots()) {
    if (s.start) points.push_back(-1);
    for (int n = 0; n < slots; ++n) points.push_back(n);
    if (s.end) points.push_back(slots);
  }
  bool fixed(int p) const { return p < 0 || p >= slots; }
  // The point's position: the fixed endpoint, or the slot's in the current plan.
  Vec2 where(int p) const { return p < 0 ? *scenario.start : p >= slots ? *scenario.end : current.position(p); }
};

}  // namespace families_detail
}  // namespace uav_relay_planner
