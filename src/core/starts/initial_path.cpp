#include "uav_relay_planner/starts/initial_path.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/starts/speed_profile.h"
#include "uav_relay_planner/model/limits.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace uav_relay_planner {

namespace {

// Relative slack on the reach: a path of exactly moves * V (a free segment shrunk to the reach,
// fixed endpoints at the reach) fits; each move then exceeds V by at most this, far inside the
// evaluator's kFeasibilityTolerance.
constexpr double kReachSlack = 1e-9;


std::string point(const Vec2& p) { return "(" + format_number(p.x()) + ", " + format_number(p.y()) + ")"; }

// OMPL keeps its random generators inside the sampler, the planner and the simplifier; these
// subclasses seed them so a run with a given seed is repeatable in any process.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, unsigned seed) : RealVectorStateSampler(space) {
    if (seed != 0) rng_.setLocalSeed(seed);
  }
};

class SeededRRTstar : public og::RRTstar {
 public:
  SeededRRTstar(const ob::SpaceInformationPtr& si, unsigned seed) : RRTstar(si) {
    if (seed != 0) rng_.setLocalSeed(seed);
  }
};

class SeededPRMstar : public og::PRMstar {
 public:
  SeededPRMstar(const ob::SpaceInformationPtr& si, unsigned seed) : PRMstar(si) {
    if (seed != 0) rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, unsigned seed) : PathSimplifier(si) {
    if (seed != 0) rng_.setLocalSeed(seed);
  }
};

// Where the UAV may be: in the flight area and clear of every inflated zone, with the margin the
// SCP rows keep, so the OMPL path is a valid start for them.
struct Airspace {
  const Scenario& scenario;
  bool point_clear(const Vec2& p) const { return uav_relay_planner::point_clear(scenario, p, kKeepOutMargin_m); }
  bool segment_clear(const Vec2& a, const Vec2& b) const {
    if (!point_clear(a) || !point_clear(b)) return false;  // the area is convex: ends suffice
    for (const NoFlyZone& zone : scenario.no_fly_zones)
      if (segment_penetration_m(zone, a, b, scenario.clearance_m) > -kKeepOutMargin_m) return false;
    return true;
  }
};

Vec2 to_vec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return Vec2(r->values[0], r->values[1]);
}

// Exact straight-line check (no sampling resolution): a motion is valid iff its segment is clear.
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const Airspace& airspace)
      : MotionValidator(si), airspace_(airspace) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = airspace_.segment_clear(to_vec(s1), to_vec(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // Longest clear prefix by bisection (the planners only use it to extend towards s2).
    const Vec2 a = to_vec(s1), b = to_vec(s2);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (airspace_.segment_clear(a, a + mid * (b - a)) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) {
      auto* r = last_valid.first->as<ob::RealVectorStateSpace::StateType>();
      r->values[0] = a.x() + lo * (b.x() - a.x());
      r->values[1] = a.y() + lo * (b.y() - a.y());
    }
    last_valid.second = lo;
    return false;
  }

 private:
  const Airspace& airspace_;
};

// The state space bounds: the flight area, else every point of interest widened generously.
Eigen::AlignedBox2d planning_bounds(const Scenario& s, const Vec2& from, const Vec2& to) {
  if (s.flight_area) return Eigen::AlignedBox2d(s.flight_area->min_m, s.flight_area->max_m);
  Eigen::AlignedBox2d box(from, to);
  for (const Vec3* node : {&s.alice, &s.bob}) box.extend(Vec2(node->x(), node->y()));
  for (const Vec3& eve : s.eves) box.extend(Vec2(eve.x(), eve.y()));
  double largest = 0.0;
  for (const NoFlyZone& zone : s.no_fly_zones) {
    const Vec2 c = zone_center(zone);
    const double r = bounding_radius_m(zone);
    box.extend(c - Vec2::Constant(r));
    box.extend(c + Vec2::Constant(r));
    largest = std::max(largest, r);
  }
  const double margin = std::max({200.0, 0.5 * box.sizes().maxCoeff(), 2.0 * (largest + s.clearance_m)});
  return Eigen::AlignedBox2d(box.min() - Vec2::Constant(margin), box.max() + Vec2::Constant(margin));
}

double path_length_m(const std::vector<Vec2>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

// A free endpoint that falls in a zone is moved to the nearest clear point on rings around it. The
// rings are spaced so the last one lies beyond every zone (inflated by the clearance): however big
// the zones, some ring point is clear of them (issue 20, item 10: a 12 km zone outran 400 rings of
// V dt = 25 m), unless the flight area excludes it.
std::optional<Vec2> nearest_clear_point(const Airspace& airspace, const Vec2& p, double step_m) {
  if (airspace.point_clear(p)) return p;
  const Scenario& scenario = airspace.scenario;
  constexpr int kRings = 400;
  double reach_m = 0.0;  // past this distance from p no zone remains
  for (const NoFlyZone& zone : scenario.no_fly_zones)
    reach_m = std::max(reach_m, (zone_center(zone) - p).norm() + bounding_radius_m(zone) + scenario.clearance_m);
  reach_m += 2.0 * kKeepOutMargin_m + 1.0;
  const double ring = std::max({step_m, 1.0, reach_m / kRings});
  for (int k = 1; k <= kRings; ++k) {
    for (int j = 0; j < 32; ++j) {
      const double angle = 2.0 * M_PI * j / 32.0;
      const Vec2 q = p + k * ring * Vec2(std::cos(angle), std::sin(angle));
      if (airspace.point_clear(q)) return q;
    }
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(PathStatus status) {
  switch (status) {
    case PathStatus::kFound: return "found";
    case PathStatus::kStartBlocked: return "start_blocked";
    case PathStatus::kGoalBlocked: return "goal_blocked";
    case PathStatus::kNoPath: return "no_path";
    case PathStatus::kTooLong: return "too_long";
    case PathStatus::kStopped: return "stopped";
  }
  return "unknown";
}

PathResult plan_obstacle_free_path(const Scenario& scenario, const Vec2& from, const Vec2& to,
                                   const InitialPathOptions& options, const StopCondition& should_stop) {
  const auto began = std::chrono::steady_clock::now();
  const Airspace airspace{scenario};
  PathResult result;
  auto done = [&](PathStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return result;
  };
  if (!airspace.point_clear(from))
    return done(PathStatus::kStartBlocked, "initial path: its start " + point(from) +
                                               " lies in a no-fly zone (inflated by clearance_m) or outside flight_area");
  if (!airspace.point_clear(to))
    return done(PathStatus::kGoalBlocked, "initial path: its end " + point(to) +
                                              " lies in a no-fly zone (inflated by clearance_m) or outside flight_area");

  if (airspace.segment_clear(from, to)) {
    result.waypoints = {from, to};
  } else {
    // Outcomes are reported through PathResult. OMPL's log level is a plain global: set it once,
    // not from every concurrent solve.
    static std::once_flag quiet;
    std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); });
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    const Eigen::AlignedBox2d box = planning_bounds(scenario, from, to);
    ob::RealVectorBounds bounds(2);
    for (int i = 0; i < 2; ++i) {
      bounds.setLow(i, box.min()(i));
      bounds.setHigh(i, box.max()(i));
    }
    space->setBounds(bounds);
    const unsigned seed = options.seed;
    space->setStateSamplerAllocator(
        [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });

    og::SimpleSetup setup(space);
    const ob::SpaceInformationPtr si = setup.getSpaceInformation();
    setup.setStateValidityChecker([&airspace](const ob::State* s) { return airspace.point_clear(to_vec(s)); });
    si->setMotionValidator(std::make_shared<SegmentValidator>(si, airspace));
    ob::ScopedState<> start(space), goal(space);
    start[0] = from.x(); start[1] = from.y();
    goal[0] = to.x(); goal[1] = to.y();
    setup.setStartAndGoalStates(start, goal, 1e-6 * std::max(1.0, box.sizes().maxCoeff()));
    setup.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    if (options.planner == "prmstar") setup.setPlanner(std::make_shared<SeededPRMstar>(si, seed));
    else setup.setPlanner(std::make_shared<SeededRRTstar>(si, seed));
    setup.setup();

    int iterations = 0;
    const int cap = options.max_iterations;
    // The caller's condition (overall time limit, cancel) ends the search too, not only OMPL's own budget.
    const ob::PlannerTerminationCondition stop = ob::plannerOrTerminationCondition(
        ob::plannerOrTerminationCondition(
            ob::timedPlannerTerminationCondition(options.time_budget_s),
            ob::PlannerTerminationCondition([&iterations, cap] { return ++iterations > cap; })),
        ob::PlannerTerminationCondition([&should_stop] { return should_stop && should_stop(); }));
    setup.solve(stop);
    if (!setup.haveExactSolutionPath() && should_stop && should_stop()) {
      return done(PathStatus::kStopped, "initial path: OMPL " + options.planner +
                                            " stopped (time limit or cancel) before it found a path");
    }
    if (!setup.haveExactSolutionPath()) {
      return done(PathStatus::kNoPath, "initial path: OMPL " + options.planner + " found no obstacle-free path from " +
                                           point(from) + " to " + point(to) + " within " +
                                           format_number(options.time_budget_s) + " s / " + std::to_string(cap) +
                                           " iterations (is the end walled off by no-fly zones?)");
    }
    og::PathGeometric path = setup.getSolutionPath();
    if (options.simplify_time_s > 0.0) {
      // With a seed, a fixed amount of work (simplifyMax), so the path does not depend on the clock.
      if (seed != 0) SeededSimplifier(si, seed).simplifyMax(path);
      else SeededSimplifier(si, seed).simplify(path, options.simplify_time_s);
    }
    for (std::size_t i = 0; i < path.getStateCount(); ++i) result.waypoints.push_back(to_vec(path.getState(i)));
    result.waypoints.front() = from;  // exact ends (the goal region has a tiny tolerance)
    result.waypoints.back() = to;
    for (std::size_t i = 0; i + 1 < result.waypoints.size(); ++i) {
      if (!airspace.segment_clear(result.waypoints[i], result.waypoints[i + 1]))
        return done(PathStatus::kNoPath, "initial path: the OMPL path is not clear after simplification");
    }
  }
  result.length_m = path_length_m(result.waypoints);
  const double reach = scenario.moves() * scenario.step_m();
  if (result.length_m > reach * (1.0 + kReachSlack)) {
    return done(PathStatus::kTooLong, "initial path: the shortest obstacle-free path found is " +
                                          format_number(result.length_m) + " m, longer than the " +
                                          format_number(reach) +
                                          " m the UAV can fly in the horizon (max_speed_mps * slot_s per move)");
  }
  return done(PathStatus::kFound, "initial path: " + std::to_string(result.waypoints.size()) + " waypoints, " +
                                      format_number(result.length_m) + " m");
}

namespace {

// With an acceleration limit, the ramp ends of edge e of `edges` (speed_profile.h): free at the
// path's ends (the velocity there is free), a / 2 into and out of each corner, so a turn of any
// angle changes the move by at most |d_out| + |d_in| <= a.
// A fixed start is left from rest and a fixed end reached at rest when the vehicle profile says so.
RampEnds corner_ramp(const Scenario& s, size_t e, size_t edges) {
  constexpr double kCornerEnd = -0.5;  // (1 + kCornerEnd) a = a / 2
  const bool rest_start = s.start && s.start_velocity_mps().norm() == 0.0;
  const bool rest_end = s.end && s.vehicle.end_at_rest;
  return RampEnds{e == 0 ? (rest_start ? 0.0 : kFreeEnd) : kCornerEnd,
                  e + 1 == edges ? (rest_end ? 0.0 : kFreeEnd) : kCornerEnd};
}

// A start a little inside the limit: the SCP's accel rows are held slightly tighter than A
// (families/accel.cpp), and a start on its own rows keeps every step feasible.
constexpr double kStartAccelShare = 0.99;

}  // namespace

std::optional<Plan> path_plan(const Scenario& scenario, const std::vector<Vec2>& path) {
  if (path.empty()) return std::nullopt;
  const int slots = scenario.slots();
  const int moves = scenario.moves();
  const double step = scenario.step_m();
  const bool ramped = scenario.max_accel_mps2.has_value();
  const double accel_m = ramped ? kStartAccelShare * *scenario.max_accel_mps2 * scenario.slot_s * scenario.slot_s : 0.0;
  std::vector<Vec2> corners{path.front()};
  for (size_t i = 1; i < path.size(); ++i)
    if ((path[i] - corners.back()).norm() > 0.0) corners.push_back(path[i]);
  // Moves per edge: enough for V (and the ramps, with a limit), then the spare ones where the
  // moves are longest.
  const size_t edges = corners.size() - 1;
  std::vector<int> count(edges, 0);
  std::vector<double> length(edges, 0.0);
  int used = 0;
  for (size_t e = 0; e < edges; ++e) {
    length[e] = (corners[e + 1] - corners[e]).norm();
    // An edge of exactly k moves (a straight line shrunk to the reach) needs k, not k + 1.
    const int needed = ramped ? fewest_ramped_moves(length[e], accel_m, step, corner_ramp(scenario, e, edges), moves)
                              : checked_count(std::ceil(length[e] / step * (1.0 - kReachSlack)), moves);  // -1: more than the horizon has
    if (needed < 0) return std::nullopt;
    count[e] = std::max(1, needed);
    used += count[e];
    if (used > moves) return std::nullopt;
  }
  for (int spare = moves - used; spare > 0 && edges > 0; --spare) {
    size_t longest = 0;
    for (size_t e = 1; e < edges; ++e)
      if (length[e] / count[e] > length[longest] / count[longest]) longest = e;
    ++count[longest];
  }
  // The points after path.front(), one per move; the rest (only when there are no edges) hover.
  std::vector<Vec2> after;
  for (size_t e = 0; e < edges; ++e) {
    if (!ramped) {
      for (int j = 1; j <= count[e]; ++j) after.push_back(corners[e] + (double(j) / count[e]) * (corners[e + 1] - corners[e]));
      continue;
    }
    const std::vector<double> d = ramped_moves_m(length[e], count[e], accel_m, step, corner_ramp(scenario, e, edges));
    const Vec2 direction = (corners[e + 1] - corners[e]) / length[e];
    double flown = 0.0;
    for (size_t j = 0; j < d.size(); ++j) {
      flown += d[j];
      after.push_back(j + 1 == d.size() ? corners[e + 1] : Vec2(corners[e] + flown * direction));
    }
  }
  while (static_cast<int>(after.size()) < moves) after.push_back(corners.back());
  Plan plan = hover_plan(slots, path.front());
  for (int n = 0; n < slots; ++n) {
    const int k = scenario.start ? n : n - 1;  // index into `after`; -1 = path.front() itself
    plan.set_position(n, k < 0 ? path.front() : after[k]);
  }
  set_equal_power(scenario, plan);
  return plan;
}

std::vector<Plan> obstacle_free_start_plans(const Scenario& scenario, const InitialPathOptions& options, int count,
                                            std::string& failure, std::vector<Vec2>* first_path,
                                            const StopCondition& should_stop) {
  const Airspace airspace{scenario};
  const Plan line = straight_line_trajectory(scenario);
  auto endpoint = [&](const std::optional<Vec2>& fixed, const Vec2& fallback) -> std::optional<Vec2> {
    if (fixed) return *fixed;
    return nearest_clear_point(airspace, fallback, scenario.step_m());
  };
  const std::optional<Vec2> from = endpoint(scenario.start, line.position(0));
  const std::optional<Vec2> to = endpoint(scenario.end, line.position(line.slots() - 1));
  std::vector<Plan> plans;
  if (!from || !to) {
    failure = "initial path: no clear point near the default " + std::string(!from ? "start " : "end ") +
              point(!from ? line.position(0) : line.position(line.slots() - 1)) + " for the free endpoint";
    return plans;
  }
  for (int i = 0; i < std::max(1, count); ++i) {
    InitialPathOptions o = options;
    if (o.seed != 0) o.seed += static_cast<unsigned>(i);
    if (i > 0 && should_stop && should_stop()) break;  // keep the paths found so far
    const PathResult path = plan_obstacle_free_path(scenario, *from, *to, o, should_stop);
    if (!path.found()) {
      if (plans.empty()) failure = path.message;
      break;
    }
    std::optional<Plan> plan = path_plan(scenario, path.waypoints);
    if (!plan) {
      if (plans.empty()) {
        // The advice matches the cause: too long for the horizon, or (with an acceleration limit)
        // too slow through its corners, where shorter slots do not help; else too many corners.
        const std::string head = "initial path: the " + format_number(path.length_m) + " m path with " +
                                 std::to_string(path.waypoints.size()) + " corners ";
        const double reach_m = scenario.moves() * scenario.step_m();
        if (path.length_m > reach_m)
          failure = head + "is longer than the " + format_number(reach_m) +
                    " m the UAV can fly in horizon_s at max_speed_mps; lengthen horizon_s or raise max_speed_mps";
        else if (scenario.max_accel_mps2)
          failure = head + "cannot be flown in horizon_s under max_accel_mps2 " + format_number(*scenario.max_accel_mps2) +
                    " (the UAV slows down at each corner); raise max_accel_mps2 or lengthen horizon_s";
        else
          failure = head + "does not fit the slots (each corner must be a slot); shorten slot_s";
      }
      break;
    }
    if (plans.empty() && first_path) *first_path = path.waypoints;
    plans.push_back(std::move(*plan));
    if (path.waypoints.size() == 2) break;  // the straight line is clear: other seeds give the same
  }
  // With a free endpoint, hovering at a clear point (the fixed one, if any) is always feasible.
  if (plans.empty() && (!scenario.start || !scenario.end)) {
    Plan hover = hover_plan(scenario.slots(), scenario.start ? *from : *to);
    set_equal_power(scenario, hover);
    plans.push_back(std::move(hover));
  }
  return plans;
}

}  // namespace uav_relay_planner
