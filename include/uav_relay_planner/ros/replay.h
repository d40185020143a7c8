// Replaying a RelayPlan in time (relay_sim_node). Header-only, no node handle needed.
#pragma once

#include <geometry_msgs/Point.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "uav_relay_planner/RelayPlan.h"

namespace uav_relay_planner {
namespace ros_bridge {

// Why a plan cannot be replayed, or "" when it can: at least one slot, a positive finite slot
// length, finite positions, and per-slot arrays of one length (rates may be empty).
inline std::string replay_problem(const RelayPlan& p) {
  const std::size_t n = p.positions.size();
  if (n == 0) return "the plan has no slots";
  if (!(std::isfinite(p.slot_s) && p.slot_s > 0.0)) return "slot_s must be a finite number > 0";
  if (p.source_power_w.size() != n || p.relay_power_w.size() != n) return "power arrays do not have one entry per slot";
  for (const auto* v : {&p.rate_relay, &p.rate_bob, &p.rate_eve}) {
    if (!v->empty() && v->size() != n) return "rate arrays do not have one entry per slot";
  }
  for (const auto& q : p.positions) {
    if (!(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))) return "a position is not finite";
  }
  return "";
}

// Mission length of a replay: N * slot_s.
inline double replay_duration(const RelayPlan& p) { return static_cast<double>(p.positions.size()) * p.slot_s; }

// The slot (0-based) that mission time t falls in, clamped to [0, N-1].
inline int slot_at(const RelayPlan& p, double t) {
  const int n = static_cast<int>(p.positions.size());
  if (n == 0) return -1;
  const double s = std::floor(t / p.slot_s);
  if (!(s >= 0.0)) return 0;
  return static_cast<int>(std::min<double>(s, n - 1));
}

// The UAV position at mission time t: slot n's position belongs to its midpoint (n + 0.5) * slot_s
// and positions are interpolated linearly between midpoints (held before the first and after
// the last).
inline geometry_msgs::Point position_at(const RelayPlan& p, double t) {
  const std::size_t n = p.positions.size();
  if (n == 0) return geometry_msgs::Point();
  const double u = t / p.slot_s - 0.5;  // in units of slots, 0 at the first midpoint
  if (!(u > 0.0)) return p.positions.front();
  if (u >= static_cast<double>(n - 1)) return p.positions.back();
  const std::size_t i = static_cast<std::size_t>(std::floor(u));
  const double f = u - static_cast<double>(i);
  const geometry_msgs::Point& a = p.positions[i];
  const geometry_msgs::Point& b = p.positions[std::min(i + 1, n - 1)];
  geometry_msgs::Point q;
  q.x = a.x + f * (b.x - a.x);
  q.y = a.y + f * (b.y - a.y);
  q.z = a.z + f * (b.z - a.z);
  return q;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
