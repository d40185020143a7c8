// The obstacle-free initial trajectory: an OMPL path around the no-fly zones (RRT* or PRM* on a
// bounded 2-D RealVectorStateSpace, exact validity and motion checks, then simplification),
// time-parameterised into the N slots. Used as the starting plan whenever zones exist.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

enum class PathStatus {
  kFound,         // an obstacle-free path within reach
  kStartBlocked,  // the path's start lies in a zone (inflated) or outside the flight area
  kGoalBlocked,   // the path's end lies in a zone or outside the flight area
  kNoPath,        // no path found within the budget (e.g. the end is walled off)
  kTooLong,       // a path exists but the UAV cannot fly it in the horizon
  kStopped,       // `should_stop` ended the search before a path was found (time limit, cancel)
};

// Polled by the OMPL planner while it searches; true = stop now.
using StopCondition = std::function<bool()>;

std::string to_string(PathStatus status);

struct PathResult {
  PathStatus status = PathStatus::kNoPath;
  std::vector<Vec2> waypoints;  // from .. to, clear of every zone with kKeepOutMargin_m
  double length_m = 0.0;
  double planning_time_s = 0.0;
  std::string message;          // what happened, naming the cause on failure
  bool found() const { return status == PathStatus::kFound; }
};

// An obstacle-free path from `from` to `to` (the scenario's zones, clearance, flight area).
// `should_stop` (if set) ends the search early, e.g. the caller's overall time limit or a cancel.
PathResult plan_obstacle_free_path(const Scenario& scenario, const Vec2& from, const Vec2& to,
                                   const InitialPathOptions& options, const StopCondition& should_stop = {});

// Time-parameterises `path` (path.front() is the fixed start or, when free, slot 1; path.back()
// the fixed end or slot N) into the scenario's slots with at most V per move: every path vertex
// is a slot (so no straight flight between slots cuts a corner) and the moves are spread over the
// horizon as evenly as that allows. With max_accel_mps2 each edge's moves follow a speed ramp
// (speed_profile.h) that slows to a / 2 per move into every corner, so the plan respects the
// limit. Equal power. Empty when the path needs more moves than N+1.
std::optional<Plan> path_plan(const Scenario& scenario, const std::vector<Vec2>& path);

// The zone-aware initial plan: OMPL path between the scenario's start and end (a free end is
// replaced by the default initial segment's end, moved out of any zone). `count` paths with seeds
// seed, seed+1, ... On failure returns no plan and sets `failure` to the reason. `should_stop`
// is polled inside OMPL; once it is true no further path is planned.
std::vector<Plan> obstacle_free_start_plans(const Scenario& scenario, const InitialPathOptions& options, int count,
                                            std::string& failure, std::vector<Vec2>* first_path = nullptr,
                                            const StopCondition& should_stop = {});

}  // namespace uav_relay_planner
