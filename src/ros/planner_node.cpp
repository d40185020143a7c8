// planner_node: the secure relay planner as a ROS service and action (README "planner_node" lists
// its topics, services, actions, parameters and tf use).
//
//   service ~plan_relay  (uav_relay_planner/PlanRelay: a PlanRequest in, a RelayPlan out)
//   action  ~plan_action (uav_relay_planner/PlanRelayAction: the same, with feedback and cancel)
//   latched ~plan (RelayPlan), ~path (nav_msgs/Path), ~trajectory
//           (trajectory_msgs/MultiDOFJointTrajectory: the flight reference at setpoint_rate_hz),
//           ~markers (visualization_msgs/MarkerArray): the last feasible plan, never a cancelled one
//   streamed ~setpoint/pose, ~setpoint/twist at setpoint_rate_hz, ~mavros_trajectory released
//           when MAVROS must receive it (setpoints.h)
//   params  ~scenario/* (the keys of config/paper.yaml), ~mode ("best"), ~world_frame ("map"):
//           re-read for every request, so `rosparam set` applies to the next one;
//           ~base_frame ("base_link": the UAV frame for ENDPOINT_CURRENT), ~threads (4),
//           ~max_waiting_requests (2; threads >= max_waiting_requests + 2): read at start-up
//   replanning (replanner.h): service ~replan (Replan), subscribes ~eves (EveEstimates),
//           ~relay_state (RelayState: the mission time) and, when ~odom_topic is set,
//           that nav_msgs/Odometry topic (the UAV velocity, also for an ENDPOINT_CURRENT start
//           under max_accel_mps2); params ~replan_lead_time_s,
//           ~replan_distance_m, ~replan_time_scale, ~replan_mode, ~odom_topic
//
// Threads. Service calls run on the global queue served by ~threads spinner threads. The action
// server has its own callback queue and spinner thread, so a cancel or a status request is
// always handled, however many service calls are waiting (its goals execute on actionlib's own
// thread). A ~plan_relay or ~replan call that finds ~max_waiting_requests calls already waiting
// for the solver is answered at once with success = false, "busy: ..." (call_admission.h); ~eves
// and closed-loop replans run on the replanner's own worker thread and hold no spinner thread.
//
// Every request builds its own Scenario / PlannerOptions and the core keeps its solver state per
// plan_relay() call. The core takes its Ipopt lock only around MUMPS solves (ipopt_solver.cpp);
// the node schedules whole plan_relay() calls on ~max_concurrent_solves slots (solver_slots.h,
// default 2: two solves at once on two cores), so a queued action goal can be cancelled before it
// starts and its wait does not count toward its time_limit_s (requests still parse, validate,
// convert and publish concurrently).
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/TransformStamped.h>
#include <malloc.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/PlanRelayAction.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/call_admission.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/logger_services.h"
#include "uav_relay_planner/ros/markers.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/ros/replanner.h"
#include "uav_relay_planner/ros/setpoints.h"
#include "uav_relay_planner/ros/solver_slots.h"
#include "uav_relay_planner/ros/trajectory.h"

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

struct NodeParams {
  std::string base_frame = "base_link";  // UAV body frame (REP-105) for ENDPOINT_CURRENT
  int threads = 4;                       // spinner threads for service calls
  int max_waiting_requests = 2;          // service calls allowed to wait for the solver
  int max_concurrent_solves = 2;         // plan_relay() calls at once (one per free core)
};

// "2 zones (cylinder (1000, 0) r 150, polygon of 4 vertices), clearance 20 m"
std::string describe_scene(const urp::Scenario& s) {
  std::ostringstream out;
  auto xy = [](const std::optional<urp::Vec2>& p) {
    std::ostringstream o;
    if (p) {
      o << "(" << p->x() << ", " << p->y() << ")";
    } else {
      o << "free";
    }
    return o.str();
  };
  out << "start " << xy(s.start) << ", end " << xy(s.end) << ", " << s.no_fly_zones.size() << " no-fly zone(s)";
  if (!s.no_fly_zones.empty()) {
    out << " [";
    for (std::size_t i = 0; i < s.no_fly_zones.size(); ++i) {
      const urp::NoFlyZone& z = s.no_fly_zones[i];
      out << (i ? "; " : "");
      if (z.shape == urp::NoFlyZone::Shape::kCylinder) {
        out << "cylinder (" << z.center.x() << ", " << z.center.y() << ") r " << z.radius_m << " m";
      } else {
        out << "polygon of " << z.vertices.size() << " vertices";
      }
    }
    out << "], clearance " << s.clearance_m << " m";
  }
  out << (s.flight_area ? ", a flight area" : ", no flight area");
  return out.str();
}

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& pnh, const NodeParams& params, const rb::ReplanSettings& replan)
      : pnh_(pnh),
        params_(params),
        admission_(params.max_waiting_requests),
        solve_slots_(params.max_concurrent_solves),
        tf_listener_(tf_buffer_),
        plan_pub_(pnh.advertise<urp::RelayPlan>("plan", 1, true)),
        path_pub_(pnh.advertise<nav_msgs::Path>("path", 1, true)),
        trajectory_pub_(pnh.advertise<trajectory_msgs::MultiDOFJointTrajectory>("trajectory", 1, true)),
        markers_pub_(pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true)),
        setpoints_(pnh),
        action_nh_(make_action_nh(pnh, &action_queue_)),
        action_(action_nh_, "plan_action", [this](const urp::PlanRelayGoalConstPtr& goal) { on_goal(goal); }, false),
        action_spinner_(1, &action_queue_) {
    service_ = pnh.advertiseService("plan_relay", &PlannerNode::on_plan, this);
    replanner_.emplace(pnh, replan, [this] { return rb::load_node_defaults(pnh_); },
                       [this](const urp::RelayPlan& plan) { publish(plan); }, solve_slots_, admission_);
    action_.start();
    action_spinner_.start();
  }

  // Plans one request and, when feasible, publishes it on the latched topics. The one entry point
  // for every way a plan is asked for (service, action, and replanning built on top).
  Outcome plan_and_publish(const urp::PlanRequest& request, const char* via, const urp::ProgressCallback& progress,
                           const std::function<bool()>& keep_waiting) {
    Outcome out;
    rb::PlanInput in;
    try {
      const rb::NodeDefaults defaults = rb::load_node_defaults(pnh_);  // re-read per request
      rb::check_mission_start(request, ros::Time::now());  // before tf and the solve
      const std::optional<urp::Vec3> uav = current_position(request, defaults.world_frame);
      in = rb::plan_input_from_request(request, defaults, uav ? std::optional<urp::Vec2>(uav->head<2>()) : std::nullopt);
      if (uav) start_at_current_height(in, uav->z());
      if (request.start == urp::PlanRequest::ENDPOINT_CURRENT) start_at_current_velocity(in);
      out.plan.header.frame_id = defaults.world_frame;
    } catch (const urp::InputError& e) {
      out.message = e.what();
      ROS_WARN_STREAM("plan (" << via << "): rejected: " << out.message);
      return out;
    }
    const std::string frame = out.plan.header.frame_id;
    std::unique_lock<rb::SolverSlots> solver_turn(solve_slots_, std::defer_lock);
    while (!solver_turn.try_lock_for(std::chrono::milliseconds(50))) {
      if (!keep_waiting()) {
        out.cancelled = true;
        out.message = "cancelled while waiting for the solver (another request was being planned)";
        ROS_INFO_STREAM("plan (" << via << "): " << out.message);
        return out;
      }
    }
    const ros::Time planned_at = ros::Time::now();
    urp::SolveResult r;
    try {
      r = urp::plan_relay(in.scenario, in.options, in.mode, progress);
    } catch (const urp::InputError& e) {  // validated already; kept for safety
      out.message = e.what();
      ROS_WARN_STREAM("plan (" << via << "): rejected: " << out.message);
      return out;
    }
    solver_turn.unlock();
    malloc_trim(0);  // a large solve's buffers go back to the system (glibc keeps them otherwise)
    out.success = r.success();
    out.cancelled = r.status == urp::SolveStatus::kCancelled;
    const std::string status = urp::to_string(r.status);
    out.message = r.message.empty() || r.message == status ? status : status + ": " + r.message;
    // mission_start 0: header.stamp; that 0 too: the plan starts when it is ready.
    const ros::Time mission_start = !request.mission_start.isZero() ? request.mission_start
                    : !request.header.stamp.isZero() ? request.header.stamp
                                                     : ros::Time::now();
    out.plan = rb::to_plan_msg(urp::scenario_for_mode(in.scenario, in.mode), in.options, r, in.mode, frame, mission_start,
                               planned_at);
    out.history = rb::to_msg(r.history);
    ROS_INFO("plan (%s): mode %s, N %d, avg secrecy rate %.6f bps/Hz, %s, status %s, %.3f s", via,
             urp::to_string(in.mode).c_str(), in.scenario.slots(), r.evaluation.avg_secrecy_rate_bps_hz,
             r.evaluation.feasible ? "feasible" : "infeasible", urp::to_string(r.status).c_str(), r.solve_time_s);
    // A cancelled plan goes back to its caller only: a flight stack must not fly a half-solved plan.
    if (out.success && !out.cancelled) publish(out.plan);
    return out;
  }

 private:
  static ros::NodeHandle make_action_nh(const ros::NodeHandle& pnh, ros::CallbackQueue* queue) {
    ros::NodeHandle nh(pnh);
    nh.setCallbackQueue(queue);
    return nh;
  }

  // Under an acceleration limit a plan from where the UAV is starts at its current velocity (the
  // first hop's second difference counts it): from odometry when ~odom_topic is set and recent,
  // else from the plan being replayed; with neither the start velocity stays free.
  void start_at_current_velocity(rb::PlanInput& in) {
    if (!in.scenario.max_accel_mps2 || !replanner_ || urp::mode_info(in.mode).ignores_endpoints) return;
    const std::optional<urp::Vec2> velocity = replanner_->current_velocity_mps(in.scenario.max_speed_mps);
    if (!velocity) return;
    urp::InitialState state;
    state.velocity_mps = *velocity;
    state.eve_information_bits_per_hz.assign(in.scenario.eves.size(), 0.0);
    in.scenario.initial_state = state;
    urp::validate(in.scenario);
  }

  // A plan from where the UAV is, at a height other than the plan's altitude, climbs (or descends)
  // there first (the reference's climb, vehicle.start_altitude_m), rather than dropping the height.
  // Within 1 cm it counts as at altitude (a hovering UAV's tf noise must not add a climb).
  static void start_at_current_height(rb::PlanInput& in, double z_m) {
    if (urp::mode_info(in.mode).ignores_endpoints || std::abs(z_m - in.scenario.altitude_m) <= 0.01) return;
    in.scenario.vehicle.start_altitude_m = z_m;
    urp::validate(in.scenario);
  }

  // The UAV's position in the world frame from tf at the request stamp, for ENDPOINT_CURRENT.
  std::optional<urp::Vec3> current_position(const urp::PlanRequest& request, const std::string& world_frame) {
    if (request.start != urp::PlanRequest::ENDPOINT_CURRENT) return std::nullopt;
    try {
      const geometry_msgs::TransformStamped t =
          tf_buffer_.lookupTransform(world_frame, params_.base_frame, request.header.stamp, ros::Duration(1.0));
      return urp::Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
    } catch (const std::exception& e) {
      throw urp::InputError("start: ENDPOINT_CURRENT: no tf " + world_frame + " -> " + params_.base_frame + " at " +
                            std::to_string(request.header.stamp.toSec()) + " (" + e.what() + ")");
    }
  }

  bool on_plan(urp::PlanRelay::Request& req, urp::PlanRelay::Response& res) {
    // Never let an exception escape a callback; failures go into success / message.
    try {
      // Bounded waiting: a call beyond ~max_waiting_requests is refused rather than queued.
      const rb::CallAdmission::Place place(admission_);
      if (!place.admitted()) {
        res.success = false;
        res.message = place.busy_message();
        ROS_WARN_STREAM("plan (service): " << res.message);
        return true;
      }
      Outcome out = plan_and_publish(req.request, "service", {}, [] { return ros::ok(); });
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
    auto keep_going = [this] { return !action_.isPreemptRequested() && ros::ok(); };
    try {
      auto progress = [this, keep_going](const urp::IterateRecord& rec) {
        urp::PlanRelayFeedback fb;
        fb.iterate = rb::to_msg(rec);
        action_.publishFeedback(fb);
        // Returning false stops the solve; the core then returns the best feasible plan.
        return keep_going();
      };
      Outcome out = plan_and_publish(goal->request, "action", progress, keep_going);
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

  void publish(const urp::RelayPlan& plan) {
    if (plan.status == urp::RelayPlan::STATUS_CANCELLED) return;  // never flown (see plan_and_publish)
    std::shared_ptr<const rb::SampledPlan> sampled;
    try {
      sampled = std::make_shared<const rb::SampledPlan>(rb::sample_plan(plan));
    } catch (const urp::InputError& e) {  // a plan without a reference is not flown either
      ROS_ERROR_STREAM("plan not published: " << e.what());
      return;
    }
    const nav_msgs::Path path = rb::to_path_msg(plan);
    const trajectory_msgs::MultiDOFJointTrajectory trajectory = rb::to_trajectory_msg(*sampled);
    const visualization_msgs::MarkerArray markers = rb::to_marker_array(plan);
    std::lock_guard<std::mutex> lock(publish_mutex_);
    plan_pub_.publish(plan);
    path_pub_.publish(path);
    trajectory_pub_.publish(trajectory);
    markers_pub_.publish(markers);
    setpoints_.offer(sampled, trajectory);
    if (replanner_) replanner_->set_running(plan);  // what ~replan resumes
  }

  ros::NodeHandle pnh_;
  const NodeParams params_;
  rb::CallAdmission admission_;   // ~plan_relay and ~replan calls in progress (call_admission.h)
  rb::SolverSlots solve_slots_;   // ~max_concurrent_solves plan_relay() calls at a time (see the top)
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::mutex publish_mutex_;
  ros::Publisher plan_pub_, path_pub_, trajectory_pub_, markers_pub_;
  rb::SetpointPublisher setpoints_;  // ~setpoint/*, ~mavros_trajectory
  ros::ServiceServer service_;
  ros::CallbackQueue action_queue_;
  ros::NodeHandle action_nh_;
  actionlib::SimpleActionServer<urp::PlanRelayAction> action_;
  ros::AsyncSpinner action_spinner_;
  std::optional<rb::Replanner> replanner_;  // ~replan, ~eves: the running mission, replanned
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "uav_relay_planner");
  ros::NodeHandle pnh("~");
  // rqt_logger_level must not crash the node (logger_services.h).
  const auto logger_services = rb::replace_logger_services();

  rb::NodeDefaults defaults;
  NodeParams params;
  rb::ReplanSettings replan;
  try {
    defaults = rb::load_node_defaults(pnh);
    replan = rb::load_replan_settings(pnh);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("invalid parameters, not starting: " << e.what());
    return 1;
  }
  pnh.param<std::string>("base_frame", params.base_frame, params.base_frame);
  pnh.param("threads", params.threads, params.threads);
  pnh.param("max_waiting_requests", params.max_waiting_requests, params.max_waiting_requests);
  pnh.param("max_concurrent_solves", params.max_concurrent_solves, params.max_concurrent_solves);
  if (params.max_concurrent_solves < 1 || params.max_concurrent_solves > 16) {
    ROS_FATAL_STREAM("invalid parameters, not starting: " << pnh.resolveName("max_concurrent_solves")
                     << " must be an integer in [1, 16] (got " << params.max_concurrent_solves << ")");
    return 1;
  }
  // threads >= max_waiting_requests + 2: one solving, the waiting ones, and a spare thread that
  // answers "busy" at once (otherwise extra calls would queue, unbounded, for a thread).
  if (params.base_frame.empty() || params.threads > 64 || params.max_waiting_requests < 0 ||
      params.threads < params.max_waiting_requests + 2) {
    ROS_FATAL_STREAM("invalid parameters, not starting: " << pnh.resolveName("base_frame")
                     << " must be a non-empty frame name, " << pnh.resolveName("max_waiting_requests")
                     << " an integer >= 0 and " << pnh.resolveName("threads")
                     << " an integer in [max_waiting_requests + 2, 64] (got '" << params.base_frame << "', "
                     << params.max_waiting_requests << ", " << params.threads << ")");
    return 1;
  }

  try {
    PlannerNode node(pnh, params, replan);
    ROS_INFO("planner ready: service %s, action %s; defaults: mode %s, N %d, %zu eve(s); %d threads, at most %d "
             "waiting calls, %d solve(s) at once; world frame %s, UAV frame %s; replan service %s, estimates %s, lead %g s, velocity from %s",
             pnh.resolveName("plan_relay").c_str(), pnh.resolveName("plan_action").c_str(), defaults.mode.c_str(),
             defaults.scenario.slots(), defaults.scenario.eves.size(), params.threads, params.max_waiting_requests,
             params.max_concurrent_solves, defaults.world_frame.c_str(), params.base_frame.c_str(), pnh.resolveName("replan").c_str(),
             pnh.resolveName("eves").c_str(), replan.lead_time_s,
             replan.odom_topic.empty() ? "the replayed plan" : replan.odom_topic.c_str());
    // Which zones and endpoints a request gets by default, so stale parameters show in the log.
    ROS_INFO_STREAM("planner defaults (" << pnh.resolveName("scenario") << "): " << describe_scene(defaults.scenario));
    ros::AsyncSpinner spinner(params.threads);
    spinner.start();
    ros::waitForShutdown();
    spinner.stop();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("planner_node: " << e.what());
    return 1;
  }
  return 0;
}
