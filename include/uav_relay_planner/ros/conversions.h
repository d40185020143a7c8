// ROS messages <-> the core's types (Scenario, PlannerOptions, Plan, SolveResult).
#pragma once

#include <geometry_msgs/Point.h>
#include <ros/time.h>

#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/KeepOutZone.h"
#include "uav_relay_planner/PlanIterate.h"
#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/PlanRequest.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {
namespace ros_bridge {

// A validated planning job.
struct PlanInput {
  Scenario scenario;
  PlannerOptions options;
  PlanMode mode = PlanMode::kBest;
};

// A PlanRequest -> a planning job: the node's scenario (defaults.scenario_yaml), then the request's
// overrides in order, then its nodes, start and end (see PlanRequest.msg). current_xy is the UAV's
// position for ENDPOINT_CURRENT (the node looks it up in tf); without it that choice is refused.
// The result passes validate(Scenario) and validate(PlannerOptions). Throws InputError naming the
// field on any bad input.
PlanInput plan_input_from_request(const PlanRequest& request, const NodeDefaults& defaults,
                                  const std::optional<Vec2>& current_xy = std::nullopt);

// How far a request's mission start may lie from the node's clock [s]: one day either way. A plan
// stamped far away (e.g. mission_start 4e9 s) makes every later time difference leave ROS's
// 32-bit Duration range, so it is refused at the request.
constexpr double kMaxMissionStartOffset_s = 86400.0;
// Checks the request's mission start against `now` (the node's clock): mission_start when set,
// else header.stamp when set (0 and 0: the plan starts when it is ready, nothing to check). Throws
// InputError naming mission_start (or header.stamp) when it lies more than
// kMaxMissionStartOffset_s from now.
void check_mission_start(const PlanRequest& request, const ros::Time& now);

// The request's `key: value` override lines as the core's key=value form. Refuses (InputError
// naming overrides[i]) a line that is not `key: value`, and the keys that are request fields.
std::vector<std::string> overrides_from_request(const std::vector<std::string>& lines);

// Override lines for clients: `key: value` with the value as YAML.
std::string override_line(const std::string& key, double value);
std::string zones_override(const std::vector<NoFlyZone>& zones);  // "no_fly_zones: [...]"

// Core zones <-> KeepOutZone messages. zones_from_msg throws InputError naming `field` for what the
// message can say but the core cannot (unknown type, more than kMaxNoFlyZones zones).
std::vector<KeepOutZone> zones_to_msg(const std::vector<NoFlyZone>& zones);
std::vector<NoFlyZone> zones_from_msg(const std::vector<KeepOutZone>& msgs, const std::string& field);
NoFlyZone zone_from_msg(const KeepOutZone& msg, const std::string& where);

geometry_msgs::Point to_point(const Vec3& v);
geometry_msgs::Point to_point(double x, double y, double z);
Vec3 to_vec3(const geometry_msgs::Point& p);

// A solve result -> RelayPlan (the whole scenario and the solver settings as scenario_yaml, the
// geometry, schedule, evaluation, status, the flight reference's stats). stamp: the mission start;
// planned_at: when the solve began. Without `options`, the default ones are written.
RelayPlan to_plan_msg(const Scenario& scenario, const PlannerOptions& options, const SolveResult& result, PlanMode mode,
                      const std::string& frame_id, const ros::Time& stamp, const ros::Time& planned_at = ros::Time());
RelayPlan to_plan_msg(const Scenario& scenario, const SolveResult& result, PlanMode mode,
                      const std::string& frame_id, const ros::Time& stamp, const ros::Time& planned_at = ros::Time());
PlanIterate to_msg(const IterateRecord& record);
std::vector<PlanIterate> to_msg(const std::vector<IterateRecord>& history);

// RelayPlan -> the core's types, e.g. to re-evaluate a received plan. Throws InputError when the
// per-slot arrays disagree in length.
// The scenario and solver settings a plan was planned for: its scenario_yaml, loaded and validated
// like a scenario file (an error's source is "plan.scenario_yaml", its field the key).
struct Mission {
  Scenario scenario;
  PlannerOptions options;
};
Mission mission_from_msg(const RelayPlan& plan);
Scenario scenario_from_msg(const RelayPlan& plan);  // mission_from_msg(plan).scenario
Plan plan_from_msg(const RelayPlan& plan);
// The plan's flight reference, as the planner built it (flight/reference.h): what relay_sim or a
// flight stack tracks. Throws InputError for a plan without slots or with a bad profile.
FlightReference reference_from_msg(const RelayPlan& plan);
FlightReference reference_from_msg(const RelayPlan& plan, const Scenario& scenario);  // scenario_from_msg(plan), parsed once

}  // namespace ros_bridge
}  // namespace uav_relay_planner
