// A relay plan: UAV horizontal positions and the power schedule, one entry per slot.
#pragma once

#include <vector>

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// Index n = 0..N-1 stands for the paper's slot n+1. The source never sends in the last slot and
// the relay never sends in the first (source_power_w[N-1] = relay_power_w[0] = 0).
struct Plan {
  std::vector<double> x_m;             // UAV x per slot [m]
  std::vector<double> y_m;             // UAV y per slot [m]
  std::vector<double> source_power_w;  // Alice's power per slot [W]
  std::vector<double> relay_power_w;   // relay's power per slot [W]

  int slots() const { return static_cast<int>(x_m.size()); }
  Vec2 position(int n) const { return Vec2(x_m[n], y_m[n]); }
  void set_position(int n, const Vec2& q) { x_m[n] = q.x(); y_m[n] = q.y(); }
};

// Plan with N slots, zero power, all positions at `at`.
Plan hover_plan(int slots, const Vec2& at);

}  // namespace uav_relay_planner
