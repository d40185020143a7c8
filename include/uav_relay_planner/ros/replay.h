// A RelayPlan in mission time: the one clock of the Path, the trajectory and relay_sim's replay.
// Header-only, no node handle needed.
//
// The UAV flies the evaluator's flown path (flown_path(): the fixed start if any, every slot, the
// fixed end if any) one straight flight per slot_s, the time the mobility constraint allows a
// move of max_speed_mps * slot_s. So waypoint k is at mission time k * slot_s: with a fixed start
// the start is at 0 and slot n at (n + 1) * slot_s; without one slot n is at n * slot_s. Slot n's
// schedule (powers, rates) applies in the paper's slot, mission time [n, n + 1) * slot_s, so the
// bits of the whole schedule are sent in [0, horizon_s]; a fixed end is reached one slot later.
// Mission time 0 is the plan's header.stamp.
#pragma once

#include <geometry_msgs/Point.h>
#include <ros/time.h>

#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <string>
#include <vector>

#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"

namespace uav_relay_planner {
namespace ros_bridge {

// Why a plan cannot be replayed, or "" when it can: at least one slot, a positive finite slot
// length, finite positions, nodes and endpoints, and per-slot arrays of one length (rates may be
// empty).
inline std::string replay_problem(const RelayPlan& p) {
  const std::size_t n = p.positions.size();
  if (n == 0) return "the plan has no slots";
  if (!(std::isfinite(p.slot_s) && p.slot_s > 0.0)) return "slot_s must be a finite number > 0";
  if (p.source_power_w.size() != n || p.relay_power_w.size() != n) return "power arrays do not have one entry per slot";
  for (const auto* v : {&p.rate_relay, &p.rate_bob, &p.rate_eve}) {
    if (!v->empty() && v->size() != n) return "rate arrays do not have one entry per slot";
  }
  auto finite = [](const geometry_msgs::Point& q) { return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z); };
  for (const auto& q : p.positions) {
    if (!finite(q)) return "a position is not finite";
  }
  if (!finite(p.alice)) return "alice is not finite";
  if (!finite(p.bob)) return "bob is not finite";
  for (const auto& e : p.eves) {
    if (!finite(e)) return "an eve is not finite";
  }
  if ((p.fixed_start && !finite(p.start)) || (p.fixed_end && !finite(p.end))) return "an endpoint is not finite";
  if (!std::isfinite(p.valid_from_s) || p.valid_from_s < 0.0) return "valid_from_s must be a finite number >= 0";
  return "";
}

// One point of the flown path at its mission time.
struct Waypoint {
  double t_s = 0.0;          // mission time [s]
  geometry_msgs::Point at;   // position [m] (z = the flight altitude)
  int slot = -1;             // the slot it belongs to, -1 for a fixed start / end
};

// The flown path in mission time (see the top).
inline std::vector<Waypoint> waypoints(const RelayPlan& p) {
  std::vector<Waypoint> w;
  w.reserve(p.positions.size() + 2);
  auto add = [&](const geometry_msgs::Point& q, int slot) {
    Waypoint x;
    x.t_s = static_cast<double>(w.size()) * p.slot_s;
    x.at = q;
    x.at.z = p.altitude_m;
    x.slot = slot;
    w.push_back(x);
  };
  if (p.fixed_start) add(p.start, -1);
  for (std::size_t i = 0; i < p.positions.size(); ++i) add(p.positions[i], static_cast<int>(i));
  if (p.fixed_end) add(p.end, -1);
  return w;
}

// Mission time of slot n's waypoint.
inline double slot_time(const RelayPlan& p, int n) { return (n + (p.fixed_start ? 1.0 : 0.0)) * p.slot_s; }

// Mission length of a replay: the last waypoint's time.
inline double replay_duration(const RelayPlan& p) {
  const std::size_t k = p.positions.size() + (p.fixed_start ? 1 : 0) + (p.fixed_end ? 1 : 0);
  return k == 0 ? 0.0 : static_cast<double>(k - 1) * p.slot_s;
}

// The slot (0-based) whose schedule applies at mission time t, clamped to [0, N-1].
inline int slot_at(const RelayPlan& p, double t) {
  const int n = static_cast<int>(p.positions.size());
  if (n == 0) return -1;
  const double s = std::floor(t / p.slot_s);
  if (!(s >= 0.0)) return 0;
  return static_cast<int>(std::min<double>(s, n - 1));
}

// The integral of a per-slot rate over mission time [t0, t1] (slot n's rate on [n, n + 1) * slot_s,
// 0 outside [0, N * slot_s]) [rate * s].
inline double integrate_rate(const RelayPlan& p, const std::vector<double>& rate, double t0, double t1) {
  const int n = static_cast<int>(std::min(rate.size(), p.positions.size()));
  if (!(t1 > t0) || n == 0) return 0.0;
  const double dt = p.slot_s;
  double sum = 0.0;
  const int first = std::max(0, static_cast<int>(std::floor(t0 / dt)));
  for (int k = first; k < n && k * dt < t1; ++k) {
    const double a = std::max(t0, k * dt), b = std::min(t1, (k + 1) * dt);
    if (b > a) sum += rate[k] * (b - a);
  }
  return sum;
}

// The UAV position at mission time t, linear between waypoints (held before the first and after
// the last).
inline geometry_msgs::Point position_at(const RelayPlan& p, double t) {
  const std::vector<Waypoint> w = waypoints(p);
  if (w.empty()) return geometry_msgs::Point();
  const double u = t / p.slot_s;  // in waypoints
  if (!(u > 0.0)) return w.front().at;
  if (u >= static_cast<double>(w.size() - 1)) return w.back().at;
  const std::size_t i = static_cast<std::size_t>(std::floor(u));
  const double f = u - static_cast<double>(i);
  const geometry_msgs::Point& a = w[i].at;
  const geometry_msgs::Point& b = w[std::min(i + 1, w.size() - 1)].at;
  geometry_msgs::Point q;
  q.x = a.x + f * (b.x - a.x);
  q.y = a.y + f * (b.y - a.y);
  q.z = a.z + f * (b.z - a.z);
  return q;
}

// The heading of motion at mission time t [rad, ENU: 0 = east, counter-clockwise]: the direction
// of the current straight flight, else of the last one that moved (0 if the UAV never moves).
inline double heading_at(const RelayPlan& p, double t) {
  const std::vector<Waypoint> w = waypoints(p);
  if (w.size() < 2) return 0.0;
  const double u = std::clamp(t / p.slot_s, 0.0, static_cast<double>(w.size() - 1));
  std::size_t i = std::min(static_cast<std::size_t>(std::floor(u)), w.size() - 2);
  double yaw = 0.0;
  bool found = false;
  for (std::size_t k = 0; k <= i || !found; ++k) {  // the last moving segment up to i, else the first one ahead
    if (k + 1 >= w.size()) break;
    const double dx = w[k + 1].at.x - w[k].at.x, dy = w[k + 1].at.y - w[k].at.y;
    if (std::hypot(dx, dy) > 1e-9) {
      yaw = std::atan2(dy, dx);
      found = true;
    }
  }
  return yaw;
}

// Replays plans on one mission clock: mission time t = (now - anchor) * time_scale, the anchor
// being the plan's header.stamp (its mission start). A plan with valid_from_s > 0 waits until its
// mission time reaches valid_from_s and then replaces the running one (a replan's splice); any
// other plan replaces it at once, except a segment (continues = the running plan's stamp: a
// closed-loop replan, flight/resume.h), which waits for its own stamp and then takes over with
// the mission's totals carried on. A clock that jumps backwards (e.g. a restarted bag or simulator
// under use_sim_time) resets the replay to mission time 0 at the new time, as tf clears its buffer;
// that mission start then stands for the plan's stamp: the same plan (or a replan of it) arriving
// again keeps the restarted clock rather than sending the UAV back to t = 0.
class Replay {
 public:
  Replay(double time_scale, bool loop) : time_scale_(time_scale), loop_(loop) {}

  // A received plan: "" when accepted (running or pending), else why it was refused.
  std::string offer(const RelayPlan::ConstPtr& plan, const ros::Time& now) {
    const std::string problem = plan ? replay_problem(*plan) : "no plan";
    if (!problem.empty()) return problem;
    const bool waits = current_ && (plan->valid_from_s > 0.0 || continues_current(*plan));
    if (!waits || mission_time(*plan, anchor_of(*plan), now) >= plan->valid_from_s) {
      start(plan, now);
    } else {
      pending_ = plan;
    }
    return "";
  }

  // Advances to `now` and fills the state; false while there is no plan. `switched` tells that
  // a pending plan took over (or the clock was reset) on this tick.
  struct Tick {
    bool switched = false;
    bool clock_reset = false;
  };
  bool tick(const ros::Time& now, RelayState& s, Tick* info = nullptr) {
    Tick local;
    Tick& ev = info ? *info : local;
    ev = Tick();
    if (!current_) return false;
    if (now < last_now_ - ros::Duration(1e-3)) {  // backwards: restart the mission clock here
      anchor_ = now;
      rebased_ = Rebase{current_->header.stamp, now};
      reset_totals();
      ev.clock_reset = true;
    }
    if (pending_ && mission_time(*pending_, anchor_of(*pending_), now) >= pending_->valid_from_s) {
      // The splice: same mission clock if the new plan shares the mission start.
      const RelayPlan::ConstPtr next = pending_;
      pending_.reset();
      const double t_prev = last_t_;
      const bool same_mission = next->header.stamp == current_->header.stamp;
      const bool segment = continues_current(*next);
      start(next, now);
      if (same_mission) {
        anchor_ = anchor_of(*current_);
        last_t_ = t_prev;  // keep the totals: the mission goes on
        restore_totals();
      } else if (segment) {
        restore_totals();  // the mission goes on, on the segment's clock from its t = 0
      }
      ev.switched = true;
    }
    const RelayPlan& p = *current_;
    const double duration = replay_duration(p);
    double t = std::max(0.0, mission_time(p, anchor_, now));
    bool finished = false;
    if (t >= duration) {
      if (loop_ && duration > 0.0) {
        t = std::fmod(t, duration);
      } else {
        t = duration;
        finished = true;
      }
    }
    if (t < last_t_) reset_totals();  // a loop started over
    const double t0 = std::max(0.0, last_t_);
    received_ += integrate_rate(p, p.rate_relay, t0, t);
    forwarded_ += integrate_rate(p, p.rate_bob, t0, t);
    leaked_ += integrate_rate(p, p.rate_eve, t0, t);
    last_t_ = t;
    last_now_ = now;

    s = RelayState();
    s.header.stamp = now;
    s.header.frame_id = p.header.frame_id;
    s.plan_stamp = p.header.stamp;
    s.mission_time = p.header.stamp + ros::Duration(t);
    s.slots = static_cast<int>(p.positions.size());
    s.slot = slot_at(p, t);
    s.t_s = t;
    s.time_scale = time_scale_;
    s.finished = finished;
    s.position = position_at(p, t);
    s.heading_rad = heading_at(p, t);
    const std::size_t n = static_cast<std::size_t>(s.slot);
    const bool communicating = t < p.positions.size() * p.slot_s;
    s.source_power_w = communicating ? p.source_power_w[n] : 0.0;
    s.relay_power_w = communicating ? p.relay_power_w[n] : 0.0;
    auto at = [&](const std::vector<double>& v) { return communicating && n < v.size() ? v[n] : 0.0; };
    s.rate_relay = at(p.rate_relay);
    s.rate_bob = at(p.rate_bob);
    s.rate_eve = at(p.rate_eve);
    s.secrecy_rate_bps_hz = s.rate_bob - s.rate_eve;
    s.received_bits_per_hz = received_;
    s.buffer_bits_per_hz = received_ - forwarded_;
    s.secrecy_bits_per_hz = forwarded_ - leaked_;
    const double bw = p.has_bandwidth ? p.bandwidth_hz : 0.0;
    s.buffer_bits = bw * s.buffer_bits_per_hz;
    s.secrecy_bits = bw * s.secrecy_bits_per_hz;
    return true;
  }

  const RelayPlan::ConstPtr& current() const { return current_; }
  const RelayPlan::ConstPtr& pending() const { return pending_; }

 private:
  bool continues_current(const RelayPlan& plan) const {
    return current_ && !plan.continues.isZero() && plan.continues == current_->header.stamp;
  }
  double mission_time(const RelayPlan&, const ros::Time& anchor, const ros::Time& now) const {
    return (now - anchor).toSec() * time_scale_;
  }
  // Where a plan's mission clock starts: its stamp, or the restart after a backward jump.
  ros::Time anchor_of(const RelayPlan& plan) const {
    return rebased_ && rebased_->stamp == plan.header.stamp ? rebased_->anchor : plan.header.stamp;
  }
  void start(const RelayPlan::ConstPtr& plan, const ros::Time& now) {
    saved_ = {received_, forwarded_, leaked_};
    current_ = plan;
    anchor_ = anchor_of(*plan);
    last_now_ = now;
    reset_totals();
  }
  void reset_totals() {
    received_ = forwarded_ = leaked_ = 0.0;
    last_t_ = 0.0;
  }
  void restore_totals() {
    received_ = saved_[0];
    forwarded_ = saved_[1];
    leaked_ = saved_[2];
  }

  const double time_scale_;
  const bool loop_;
  RelayPlan::ConstPtr current_, pending_;
  ros::Time anchor_, last_now_;
  struct Rebase {
    ros::Time stamp, anchor;  // the plan stamp whose mission restarted at `anchor` (a backward jump)
  };
  std::optional<Rebase> rebased_;
  double last_t_ = 0.0;
  double received_ = 0.0, forwarded_ = 0.0, leaked_ = 0.0;  // [bits/Hz] since the mission start
  std::array<double, 3> saved_{{0.0, 0.0, 0.0}};
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
