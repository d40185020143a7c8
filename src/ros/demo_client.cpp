// demo_client: plans a scenario once through the planner's service and prints the result.
//
//   params ~service (/uav_relay_planner/plan_relay), ~scenario_param (/uav_relay_planner/scenario:
//          the planner's defaults; Alice, Bob and the eves are taken from there),
//          ~mode ("": the planner's), ~overrides ([]: `key: value` lines, e.g. ["slot_s: 2"]),
//          ~wait_s (60: how long to wait for the service)
//   Every other request setting is the planner's default.
//   Replan demo: with ~move_eve_m > 0 (0), at mission time ~move_eve_at_s (30) eve 0 moves that
//   far toward the rest of the path and ~replan_service (/uav_relay_planner/replan) is called
//   with it; the relay's states (~state_topic, /relay_sim/state) around the splice are printed
//   with their distance from the old and the new plan.
//   Prints "demo_client: done" last; exits 0 on a feasible plan, 1 otherwise.
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <string>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/ros/replay.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

// Eve 0 moved `move_m` toward the nearest point of `plan` from slot `from` on.
geometry_msgs::Point moved_eve(const urp::RelayPlan& plan, int from, double move_m) {
  const geometry_msgs::Point eve = plan.eves[0];
  auto d = [&](const geometry_msgs::Point& q) { return std::hypot(q.x - eve.x, q.y - eve.y); };
  geometry_msgs::Point nearest = plan.positions.back();
  for (size_t n = std::min<size_t>(from, plan.positions.size() - 1); n < plan.positions.size(); ++n)
    if (d(plan.positions[n]) < d(nearest)) nearest = plan.positions[n];
  const double f = std::min(1.0, move_m / std::max(d(nearest), 1e-9));
  return rb::to_point(eve.x + f * (nearest.x - eve.x), eve.y + f * (nearest.y - eve.y), eve.z);
}

// The newest RelayState on a topic (of the plan stamped `stamp`, when given), kept by a spinner
// thread of its own.
class LatestState {
 public:
  LatestState(ros::NodeHandle& nh, const std::string& topic, std::optional<ros::Time> stamp = std::nullopt)
      : spinner_(1) {
    sub_ = nh.subscribe<urp::RelayState>(topic, 50, [this, stamp](const urp::RelayState::ConstPtr& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stamp || s->plan_stamp == *stamp) state_ = *s;
    });
    spinner_.start();
  }
  std::optional<urp::RelayState> get() {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_;
  }

 private:
  std::mutex mutex_;
  std::optional<urp::RelayState> state_;
  ros::Subscriber sub_;
  ros::AsyncSpinner spinner_;
};

// The replan demo (see the top). Returns 0 when the replan succeeded.
int replan_demo(ros::NodeHandle& nh, ros::NodeHandle& pnh, const urp::RelayPlan& old) {
  double move_m = 0.0, at_s = 30.0, wait_s = 60.0;
  std::string state_topic, replan_service;
  pnh.param("move_eve_m", move_m, 0.0);
  pnh.param("move_eve_at_s", at_s, 30.0);
  pnh.param("replan_wait_s", wait_s, 60.0);
  pnh.param<std::string>("state_topic", state_topic, "/relay_sim/state");
  pnh.param<std::string>("replan_service", replan_service, "/uav_relay_planner/replan");
  if (!(move_m > 0.0) || old.positions.empty() || old.eves.empty()) return 0;

  LatestState states(nh, state_topic, old.header.stamp);
  auto latest = [&] { return states.get(); };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (ros::ok() && ros::WallTime::now() < deadline && !(latest() && latest()->t_s >= at_s))
    ros::WallDuration(0.01).sleep();
  const std::optional<urp::RelayState> now = latest();
  if (!now) {
    std::printf("demo_client: no relay state of the plan on %s: no replan\n", state_topic.c_str());
    return 1;
  }
  urp::Replan srv;
  srv.request.eves = old.eves;
  srv.request.eves[0] = moved_eve(old, now->slot, move_m);
  const geometry_msgs::Point& from = old.eves[0], &to = srv.request.eves[0];
  std::printf("demo_client: t = %.1f s: eve 0 moves %.0f m from (%.1f, %.1f) to (%.1f, %.1f), toward the rest of "
              "the path; calling %s\n",
              now->t_s, std::hypot(to.x - from.x, to.y - from.y), from.x, from.y, to.x, to.y, replan_service.c_str());
  std::fflush(stdout);
  if (!ros::service::call(replan_service, srv)) {
    std::printf("demo_client: the call to %s failed\n", replan_service.c_str());
    return 1;
  }
  const urp::Replan::Response& r = srv.response;
  std::printf("demo_client: replan success: %s   message: %s\n", r.success ? "true" : "false", r.message.c_str());
  if (!r.success) return 1;
  std::printf("demo_client: the new plan takes over after slot %d (t = %.1f s); against the moved eve: the old "
              "plan %.6f bps/Hz (%s), the replanned mission %.6f bps/Hz (feasible %s)\n",
              r.resumed_at_slot - 1, r.splice_time_s, r.old_plan_avg_secrecy_rate_bps_hz,
              r.old_plan_feasible ? "feasible" : "infeasible", r.plan.avg_secrecy_rate_bps_hz,
              r.plan.feasible ? "yes" : "no");
  // The states around the splice: on the old plan up to it, on the new one after.
  double next_s = std::max(now->t_s, r.splice_time_s - 6.0);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    const std::optional<urp::RelayState> s = latest();
    if (!s || s->t_s < next_s) {
      ros::WallDuration(0.005).sleep();
      continue;
    }
    auto off = [&](const urp::RelayPlan& p) {
      const geometry_msgs::Point q = rb::position_at(p, s->t_s);
      return std::hypot(q.x - s->position.x, q.y - s->position.y);
    };
    std::printf("demo_client:   state t = %5.1f s  slot %3d  uav (%7.1f, %7.1f)  %6.1f m off the old plan, %6.1f m "
                "off the new one%s\n",
                s->t_s, s->slot + 1, s->position.x, s->position.y, off(old), off(r.plan),
                s->t_s > r.splice_time_s ? "  (after the splice)" : "");
    if (s->t_s >= r.splice_time_s + 10.0 || s->finished) break;
    next_s = s->t_s + 2.0;
  }
  std::fflush(stdout);
  return 0;
}

// The flight's end as relay_sim saw it: planned vs realized secrecy (vehicle mode).
void print_flight(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  std::string state_topic;
  double wait_s = 60.0;
  pnh.param<std::string>("state_topic", state_topic, "/relay_sim/state");
  pnh.param("flight_wait_s", wait_s, 60.0);
  LatestState states(nh, state_topic);
  auto latest = [&] { return states.get(); };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_s);
  while (ros::ok() && ros::WallTime::now() < deadline && !(latest() && latest()->finished)) ros::WallDuration(0.02).sleep();
  ros::WallDuration(0.5).sleep();  // the vehicle's last half slot
  const std::optional<urp::RelayState> s = latest();
  if (!s || s->mode != "vehicle") {
    std::printf("demo_client: flight: no vehicle state on %s (relay_sim ~mode replay?)\n", state_topic.c_str());
    return;
  }
  std::printf("demo_client: flight (vehicle in wind %.1f, %.1f m/s at the end): planned secrecy %.4f bits/Hz, realized "
              "%.4f bits/Hz (ratio %.4f), tracking error max %.2f m, Bob's shortfall %.4f bits/Hz, t = %.1f s%s\n",
              s->wind_mps.x, s->wind_mps.y, s->planned_secrecy_bits_per_hz, s->realized_secrecy_bits_per_hz,
              s->realized_ratio, s->max_tracking_error_m, s->bob_shortfall_bits_per_hz, s->t_s,
              s->finished ? "" : " (not finished)");
  std::printf("demo_client: flight energy: %.0f J flown (the plan: %.0f J in still air)\n", s->energy_used_j,
              s->planned_energy_j);
  std::fflush(stdout);
}

int run() {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string service, scenario_param, mode;
  std::vector<std::string> overrides;
  double wait_s = 60.0;
  pnh.param<std::string>("service", service, "/uav_relay_planner/plan_relay");
  pnh.param<std::string>("scenario_param", scenario_param, "/uav_relay_planner/scenario");
  pnh.param<std::string>("mode", mode, "");
  pnh.param("overrides", overrides, overrides);
  pnh.param("wait_s", wait_s, 60.0);

  urp::Scenario scenario;
  urp::PlannerOptions options;
  XmlRpc::XmlRpcValue tree;
  if (nh.getParam(scenario_param, tree)) rb::load_scenario_xmlrpc(tree, scenario, options, scenario_param);

  urp::PlanRelay srv;
  urp::PlanRequest& req = srv.request.request;
  req.alice = rb::to_point(scenario.alice);
  req.bob = rb::to_point(scenario.bob);
  for (const auto& e : scenario.eves) req.eves.push_back(rb::to_point(e));
  req.mode = mode;
  req.overrides = overrides;

  if (!ros::service::waitForService(service, ros::Duration(wait_s))) {
    std::printf("demo_client: service %s not available after %g s\ndemo_client: done\n", service.c_str(), wait_s);
    std::fflush(stdout);
    return 1;
  }
  std::string shown;
  for (const auto& o : overrides) shown += (shown.empty() ? "" : "; ") + o;
  std::printf("demo_client: calling %s (Alice, Bob, %zu eve(s); mode %s; overrides: %s)\n", service.c_str(),
              scenario.eves.size(), mode.empty() ? "default" : mode.c_str(), shown.empty() ? "none" : shown.c_str());
  std::fflush(stdout);
  const ros::WallTime t0 = ros::WallTime::now();
  if (!ros::service::call(service, srv)) {
    std::printf("demo_client: the call to %s failed\ndemo_client: done\n", service.c_str());
    std::fflush(stdout);
    return 1;
  }
  const urp::RelayPlan& p = srv.response.plan;
  std::printf("demo_client: success: %s   message: %s\n", srv.response.success ? "true" : "false",
              srv.response.message.c_str());
  if (!p.positions.empty()) {
    std::printf("demo_client: mode %s, N = %zu slots of %g s, %zu eve(s), start %s, end %s\n", p.mode.c_str(),
                p.positions.size(), p.slot_s, p.eves.size(), p.fixed_start ? "fixed" : "free",
                p.fixed_end ? "fixed" : "free");
    std::printf("demo_client: average secrecy rate %.6f bps/Hz (initial plan %.6f bps/Hz), feasible %s, max violation %.3g\n",
                p.avg_secrecy_rate_bps_hz,
                srv.response.history.empty() ? 0.0 : srv.response.history.front().avg_secrecy_rate_bps_hz,
                p.feasible ? "yes" : "no", p.max_violation);
    if (p.secrecy_bits > 0.0) std::printf("demo_client: secret bits over the mission: %.6g\n", p.secrecy_bits);
    std::printf("demo_client: status %s, %d outer / %d Ipopt iterations, %zu iterates, solve %.3f s (call %.3f s)\n",
                p.status.c_str(), p.iterations, p.ipopt_iterations, srv.response.history.size(), p.solve_time_s,
                (ros::WallTime::now() - t0).toSec());
    std::printf("demo_client: UAV from (%.1f, %.1f) to (%.1f, %.1f) at %.0f m\n", p.positions.front().x,
                p.positions.front().y, p.positions.back().x, p.positions.back().y, p.altitude_m);
    if (!p.no_fly_zones.empty()) {
      std::printf("demo_client: %zu no-fly zones (clearance %.0f m), deepest incursion %.3g m\n", p.no_fly_zones.size(),
                  p.clearance_m, p.no_fly_violation_m);
    }
  }
  const int replanned = srv.response.success ? replan_demo(nh, pnh, p) : 0;
  if (srv.response.success) print_flight(nh, pnh);
  std::printf("demo_client: done\n");
  std::fflush(stdout);
  return srv.response.success && replanned == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  ros::init(argc, argv, "demo_client");
  try {
    return run();
  } catch (const std::exception& e) {
    std::printf("demo_client: error: %s\ndemo_client: done\n", e.what());
    std::fflush(stdout);
    return 1;
  }
}
