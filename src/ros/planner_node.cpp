// planner_node: the secure relay planner as a ROS service and action.
//
//   service ~plan        (uav_relay_planner/PlanRelay)
//   action  ~plan_action (uav_relay_planner/PlanRelayAction)
//   latched ~plan (RelayPlan), ~path (nav_msgs/Path), ~markers (visualization_msgs/MarkerArray):
//           the last feasible plan
//   params  ~scenario/* (the keys of config/paper.yaml: the defaults for request fields left at 0),
//           ~mode (default plan mode, "best"), ~world_frame ("world"), ~threads (4)
//
// Requests are served concurrently (a multi-threaded spinner). Every request builds its own
// Scenario / PlannerOptions and the core keeps its solver state per plan_relay() call; the node's
// defaults are read once at start-up and never written again, so nothing mutable is shared
// between requests except the publishers (serialised by a mutex so the three latched topics
// always describe the same plan).
//
// Debian's sequential MUMPS keeps global state and crashes when two Ipopt solves run at once in
// one process; the core serialises MUMPS solves itself (ipopt_solver.cpp, mumps_mutex) and lets
// LDL^T solves run concurrently (scripts/tsan), so the node needs no lock for safety. It keeps solve_mutex_ for scheduling: whole plan_relay()
// calls take turns, so a queued action goal can be cancelled before it starts and its wait does
// not count toward its time_limit_s (requests still parse, validate, convert and publish
// concurrently).
#include <actionlib/server/simple_action_server.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/parameters.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

struct Outcome {
  bool success = false;
  std::string message;
  bool cancelled = false;
  urp::RelayPlan plan;
  std::vector<urp::PlanIterate> history;
};

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& pnh, rb::NodeDefaults defaults, std::string world_frame)
      : defaults_(std::move(defaults)),
        world_frame_(std::move(world_frame)),
        plan_pub_(pnh.advertise<urp::RelayPlan>("plan", 1, true)),
        path_pub_(pnh.advertise<nav_msgs::Path>("path", 1, true)),
        markers_pub_(pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true)),
        action_(pnh, "plan_action", [this](const urp::PlanRelayGoalConstPtr& goal) { on_goal(goal); }, false) {
    service_ = pnh.advertiseService("plan", &PlannerNode::on_plan, this);
    action_.start();
  }

 private:
  bool on_plan(urp::PlanRelay::Request& req, urp::PlanRelay::Response& res) {
    // Never let an exception escape a callback; failures go into success / message.
    try {
      Outcome out = run("service", [&] { return rb::plan_input_from_request(req, defaults_); }, {});
      res.success = out.success;
      res.message = out.message;
      res.plan = std::move(out.plan);
      res.history = std::move(out.history);
    } catch (const std::exception& e) {
      res = urp::PlanRelay::Response();
      res.success = false;
      res.message = std::string("internal error: ") + e.what();
      ROS_ERROR_STREAM("plan (service): " << res.message);
    } catch (...) {
      res = urp::PlanRelay::Response();
      res.success = false;
      res.message = "internal error: unknown exception";
      ROS_ERROR_STREAM("plan (service): " << res.message);
    }
    return true;
  }

  void on_goal(const urp::PlanRelayGoalConstPtr& goal) {
    urp::PlanRelayResult result;
    bool cancelled = false;
    try {
      auto progress = [this](const urp::IterateRecord& rec) {
        urp::PlanRelayFeedback fb;
        fb.outer = rec.outer;
        fb.inner = rec.inner;
        fb.stage = rec.stage;
        fb.avg_secrecy_rate_bps_hz = rec.avg_secrecy_rate_bps_hz;
        fb.secrecy_rate_bits_per_hz = rec.secrecy_rate_bits_per_hz;
        fb.max_violation = rec.max_violation;
        fb.feasible = rec.feasible;
        fb.elapsed_s = rec.elapsed_s;
        action_.publishFeedback(fb);
        // Returning false stops the solve; the core then returns the best feasible plan.
        return !action_.isPreemptRequested() && ros::ok();
      };
      Outcome out = run("action", [&] { return rb::plan_input_from_goal(*goal, defaults_); }, progress,
                        [this] { return !action_.isPreemptRequested() && ros::ok(); });
      result.success = out.success;
      result.message = out.message;
      result.plan = std::move(out.plan);
      result.history = std::move(out.history);
      cancelled = out.cancelled;
    } catch (const std::exception& e) {
      result = urp::PlanRelayResult();
      result.message = std::string("internal error: ") + e.what();
      ROS_ERROR_STREAM("plan (action): " << result.message);
    } catch (...) {
      result = urp::PlanRelayResult();
      result.message = "internal error: unknown exception";
      ROS_ERROR_STREAM("plan (action): " << result.message);
    }
    try {
      if (cancelled || action_.isPreemptRequested()) {
        action_.setPreempted(result, result.message);
      } else if (result.success) {
        action_.setSucceeded(result, result.message);
      } else {
        action_.setAborted(result, result.message);
      }
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("plan (action): could not send the result: " << e.what());
    }
  }

  // keep_waiting: false = give up waiting for the solver (the caller cancelled).
  template <typename MakeInput>
  Outcome run(const char* via, MakeInput make_input, const urp::ProgressCallback& progress,
              const std::function<bool()>& keep_waiting = [] { return ros::ok(); }) {
    Outcome out;
    rb::PlanInput in;
    try {
      in = make_input();
    } catch (const urp::InputError& e) {
      out.message = e.what();
      ROS_WARN_STREAM("plan (" << via << "): rejected: " << out.message);
      return out;
    }
    std::unique_lock<std::timed_mutex> solver_turn(solve_mutex_, std::defer_lock);
    while (!solver_turn.try_lock_for(std::chrono::milliseconds(50))) {
      if (!keep_waiting()) {
        out.cancelled = true;
        out.message = "cancelled while waiting for the solver (another request was being planned)";
        ROS_INFO_STREAM("plan (" << via << "): " << out.message);
        return out;
      }
    }
    const ros::Time stamp = ros::Time::now();
    urp::SolveResult r;
    try {
      r = urp::plan_relay(in.scenario, in.options, in.mode, progress);
    } catch (const urp::InputError& e) {  // validated already; kept for safety
      out.message = e.what();
      ROS_WARN_STREAM("plan (" << via << "): rejected: " << out.message);
      return out;
    }
    solver_turn.unlock();
    out.success = r.success();
    out.cancelled = r.status == urp::SolveStatus::kCancelled;
    const std::string status = urp::to_string(r.status);
    out.message = r.message.empty() || r.message == status ? status : status + ": " + r.message;
    out.plan = rb::to_plan_msg(urp::scenario_for_mode(in.scenario, in.mode), r, in.mode, world_frame_, stamp);
    out.history = rb::to_msg(r.history);
    ROS_INFO("plan (%s): mode %s, N %d, avg secrecy rate %.6f bps/Hz, %s, status %s, %.3f s", via,
             urp::to_string(in.mode).c_str(), in.scenario.slots(), r.evaluation.avg_secrecy_rate_bps_hz,
             r.evaluation.feasible ? "feasible" : "infeasible", urp::to_string(r.status).c_str(), r.solve_time_s);
    if (out.success) publish(out.plan);
    return out;
  }

  void publish(const urp::RelayPlan& plan) {
    const nav_msgs::Path path = rb::to_path_msg(plan);
    const visualization_msgs::MarkerArray markers = rb::to_marker_array(plan);
    std::lock_guard<std::mutex> lock(publish_mutex_);
    plan_pub_.publish(plan);
    path_pub_.publish(path);
    markers_pub_.publish(markers);
  }

  const rb::NodeDefaults defaults_;  // read-only after construction
  const std::string world_frame_;
  std::timed_mutex solve_mutex_;     // one plan_relay() at a time (scheduling, see the top)
  std::mutex publish_mutex_;
  ros::Publisher plan_pub_, path_pub_, markers_pub_;
  ros::ServiceServer service_;
  actionlib::SimpleActionServer<urp::PlanRelayAction> action_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "uav_relay_planner");
  ros::NodeHandle pnh("~");

  rb::NodeDefaults defaults;
  try {
    defaults = rb::load_node_defaults(pnh);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("invalid parameters, not starting: " << e.what());
    return 1;
  }
  std::string world_frame;
  pnh.param<std::string>("world_frame", world_frame, "world");
  int threads = 4;
  pnh.param("threads", threads, 4);
  if (world_frame.empty() || threads < 1 || threads > 64) {
    ROS_FATAL_STREAM("invalid parameters, not starting: " << pnh.resolveName("world_frame")
                     << " must be a non-empty frame name and " << pnh.resolveName("threads")
                     << " an integer in [1, 64] (got '" << world_frame << "', " << threads << ")");
    return 1;
  }

  try {
    PlannerNode node(pnh, defaults, world_frame);
    ROS_INFO("planner ready: service %s, action %s; defaults: mode %s, N %d, %zu eve(s), start %s, end %s; %d threads",
             pnh.resolveName("plan").c_str(), pnh.resolveName("plan_action").c_str(), defaults.mode.c_str(),
             defaults.scenario.slots(), defaults.scenario.eves.size(), defaults.scenario.start ? "fixed" : "free",
             defaults.scenario.end ? "fixed" : "free", threads);
    ros::AsyncSpinner spinner(threads);
    spinner.start();
    ros::waitForShutdown();
    spinner.stop();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("planner_node: " << e.what());
    return 1;
  }
  return 0;
}
