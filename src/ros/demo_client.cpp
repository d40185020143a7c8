// demo_client: plans a scenario once through the planner's service and prints the result.
//
//   params ~service (/uav_relay_planner/plan_relay), ~scenario_param (/uav_relay_planner/scenario:
//          the planner's defaults; Alice, Bob and the eves are taken from there),
//          ~mode ("": the planner's), ~overrides ([]: `key: value` lines, e.g. ["slot_s: 2"]),
//          ~wait_s (60: how long to wait for the service)
//   Every other request setting is the planner's default.
//   Prints "demo_client: done" last; exits 0 on a feasible plan, 1 otherwise.
#include <ros/ros.h>

#include <cstdio>
#include <exception>
#include <string>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/parameters.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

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
  std::printf("demo_client: done\n");
  std::fflush(stdout);
  return srv.response.success ? 0 : 1;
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
