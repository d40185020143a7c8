// Replanning the running mission on the planner node: the ~replan service, the ~eves estimates,
// the relay's state (for the mission time) and optionally odometry (for the UAV velocity). The
// node hands it every plan it publishes and a way to publish; the planning itself is the core's
// replan() (splice.h). ~replan calls block their spinner thread and count toward
// ~max_waiting_requests; ~eves and closed-loop triggers go to one worker thread (TriggerQueue). An ~eves estimate belongs to the mission it was sent for (MissionEstimate):
// a plain ~replan or a later trigger of the same mission uses it; a new mission does not.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "uav_relay_planner/EveEstimates.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/ros/call_admission.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/parameters.h"
#include "uav_relay_planner/ros/solver_slots.h"

namespace uav_relay_planner {
namespace ros_bridge {

struct ReplanSettings {
  double lead_time_s = 10.0;         // ~replan_lead_time_s: mission seconds from now to the splice;
                                     // the solve must end before it (else the replan is refused)
  double distance_m = 50.0;          // ~replan_distance_m: an ~eves estimate that moves an eve (or
                                     // changes its uncertainty radius) farther than this replans
  double time_scale = 1.0;           // ~replan_time_scale: mission seconds per ROS second, used
                                     // when no relay state of the running plan is heard
  std::string mode;                  // ~replan_mode: "" = the running plan's mode; e.g. ao, which
                                     // is quicker than best (a replan must end before its splice)
  std::string odom_topic;            // ~odom_topic: nav_msgs/Odometry of the UAV; "" = the velocity
                                     // at the splice is the replayed plan's last kept move
  double odom_timeout_s = 1.0;       // ~odom_timeout_s: older odometry is not used [ROS s]
  // The closed loop (relay_state of the vehicle, flight/resume.h): the rest of the mission planned
  // from the vehicle's actual state when it drifts off its plan or its relay falls short.
  double closed_loop_error_m = 25.0;  // ~closed_loop_tracking_error_m: relay_state.tracking_error_m
                                      // above this replans from the vehicle; 0 = never
  double closed_loop_shortfall_bits_per_hz = 5.0;  // ~closed_loop_shortfall_bits_per_hz: Bob's
                                      // shortfall grown by more than this since the running plan
                                      // began replans from the vehicle; 0 = never
  double closed_loop_lead_time_s = 3.0;  // ~closed_loop_lead_time_s: mission seconds from the
                                      // vehicle's state to the segment's start (short: the state
                                      // there is predicted; the solve must end before it)
  std::string closed_loop_mode = "ao";  // ~closed_loop_mode: the segments' planner ("" = as a
                                      // replan: ~replan_mode, else the running plan's); ao is quick
  double closed_loop_holdoff_s = 20.0;  // ~closed_loop_holdoff_s: mission seconds a new plan (or a
                                      // refused closed-loop replan) runs before the next trigger
  double min_interval_s = 0.5;       // ~replan_min_interval_s: wall seconds from the start of one
                                     // triggered replan (~eves, closed loop) to the next; a trigger
                                     // sooner waits (the newest one wins), 0 = no limit
};

// Reads the settings above from `pnh`; throws InputError naming the parameter.
ReplanSettings load_replan_settings(const ros::NodeHandle& pnh);

// The eves of a replan: positions and (empty, or one per eve) uncertainty radii [m].
struct EveSet {
  std::vector<Vec3> eves;
  std::vector<double> radius_m;
};

// The eves a plan was planned for (as the message carries them, already validated).
EveSet eves_of(const RelayPlan& plan);

// Largest horizontal move of an eve, or change of its radius, between the running eves and an
// estimate [m]; infinite when their numbers differ (a new or lost eve always replans).
double largest_eve_move_m(const EveSet& running, const EveSet& estimate);

// The eves of an estimate, checked (frame, count, finite values, radius list length, radii >= 0),
// naming the field as `where`.<field>.
EveSet eves_from_msg(const std::vector<geometry_msgs::Point>& eves, const std::vector<double>& radius_m,
                     const std::string& where);
EveSet eves_from_msg(const EveEstimates& msg, const std::string& world_frame);

// The horizontal velocity of an odometry message in `world_frame` [m/s]: its twist is in
// child_frame_id (REP-105), turned by the pose's orientation; a twist already in the world frame
// (child_frame_id empty or the world frame) is taken as is. Throws InputError naming the field
// for another pose frame or non-finite values.
Vec2 odom_velocity_mps(const nav_msgs::Odometry& msg, const std::string& world_frame);

// An ~eves estimate belongs to the mission it was sent for: the running plan's stamp when it came.
// A replan (the same header.stamp) or a segment that continues the running plan (its `continues`
// is the running stamp) carries the mission on and keeps the estimate; any other plan is a new
// mission and drops it. An estimate that comes while no mission runs is not kept (it belongs to no
// mission, so it can never steer a later one).
bool continues_mission(const std::optional<RelayPlan>& running, const RelayPlan& next);
class MissionEstimate {
 public:
  // `next` becomes the running mission (running: the one before, if any).
  void on_plan(const std::optional<RelayPlan>& running, const RelayPlan& next);
  // An estimate while `running` runs; false (not kept) when no mission runs.
  bool on_estimate(const std::optional<RelayPlan>& running, const EveSet& eves);
  // The estimate of the mission `running`, if one came for it.
  std::optional<EveSet> of(const std::optional<RelayPlan>& running) const;

 private:
  std::optional<EveSet> eves_;
  ros::Time mission_;  // the running plan's stamp when the estimate came
};

// Seconds from `from` to `to` in doubles: unlike ros::Time's operator-, never throws for stamps
// more than 2^31 s apart (a plan or message stamped far off must not poison later calls).
inline double seconds_between(const ros::Time& from, const ros::Time& to) { return to.toSec() - from.toSec(); }

// Mission time at `now` [s] of the plan stamped `plan_stamp`: from the relay's last state of that
// plan when it is stamped within 2 s of now, else from the clock at `time_scale` mission seconds per ROS s.
double mission_time_at_s(const ros::Time& now, const ros::Time& plan_stamp, const std::optional<RelayState>& state,
                         double time_scale);

// The age of an odometry message at `now` [s]: from when it was received, or from its stamp when
// that is older (a late message). A stamp in the future or 0 counts from its receipt, so odometry
// whose publisher stopped always times out.
double odom_age_s(const ros::Time& now, const ros::Time& stamp, const ros::Time& received);

// Why an odometry message cannot be used at all ("" = usable): a non-finite twist, or a non-finite
// orientation with a body-frame twist. Such a message is dropped at receipt (the previous one stays).
std::string odom_unusable(const nav_msgs::Odometry& msg);

// Under an acceleration limit a replan's first hop must follow both the measured velocity and the
// kept slots' last move (the accel family): possible only when they differ by at most
// 2 max_accel_mps2 slot_s. Returns why not ("" when they fit or there is no limit).
std::string velocity_off_path(const Vec2& measured_mps, const Vec2& flown_mps, const std::optional<double>& max_accel_mps2,
                              double slot_s);

// Triggered replans wait here for the replanner's worker thread: at most one runs at a time; a
// newer ~eves estimate replaces the one waiting (the newest wins, the replaced one is counted, never
// dropped unseen) and a closed-loop trigger waits beside it. Estimates go first: a new eve changes
// what the vehicle should fly. Plain data, so the rules are tested without ROS.
class TriggerQueue {
 public:
  struct Trigger {
    std::optional<EveSet> eves;         // an estimate to replan on
    bool from_vehicle = false;          // a closed-loop trigger (the newest relay state is used)
    int superseded = 0;                 // estimates this one replaced while they waited
  };
  // Returns how many estimates were waiting and are replaced by this one (0 or 1).
  int offer_eves(EveSet eves);
  void offer_from_vehicle();
  // The next trigger to run (estimates first), if any; its place is free again.
  std::optional<Trigger> take();
  bool empty() const { return !eves_ && !from_vehicle_; }
  bool has_eves() const { return eves_.has_value(); }

 private:
  std::optional<EveSet> eves_;
  int superseded_ = 0;
  bool from_vehicle_ = false;
};

class Replanner {
 public:
  using Publish = std::function<void(const RelayPlan&)>;
  using Defaults = std::function<NodeDefaults()>;  // the node's defaults, re-read per replan
  // `solver` is the node's solve slots and `admission` its bound on blocking calls
  // (planner_node.cpp): a ~replan call takes a place like a ~plan_relay call.
  Replanner(ros::NodeHandle& pnh, ReplanSettings settings, Defaults defaults, Publish publish,
            SolverSlots& solver, CallAdmission& admission);
  ~Replanner();  // stops the worker (a replan in flight ends first)
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  // Every plan the node publishes becomes the running mission (a replan's too).
  void set_running(const RelayPlan& plan);
  // The UAV's velocity now [m/s], for a fresh plan from ENDPOINT_CURRENT under an acceleration
  // limit: the odometry's when a recent one came, else the running plan's move at the current
  // mission time; none when neither is known (the start velocity is then free, as in a fresh plan).
  std::optional<Vec2> current_velocity_mps(double max_speed_mps) const;

 private:
  bool on_replan(Replan::Request& req, Replan::Response& res);
  void on_eves(const EveEstimates& msg);
  void on_state(const RelayState& msg);
  void on_odom(const nav_msgs::Odometry& msg);
  // Mission time now [s]: from the relay's last state of the running plan, else from the clock.
  double mission_time_now_s(const RelayPlan& running) const;
  // The odometry velocity if a recent one came (and ~odom_topic is set), clamped to max_speed_mps.
  std::optional<Vec2> measured_velocity_mps(double max_speed_mps) const;
  // Anytime (issue 21): the stages of one replan, each planned for the same splice; the first
  // feasible one is published at once, a later one only when its guaranteed rate is higher and the
  // splice is still ahead (so every plan published for a splice is at least the one before).
  struct AnytimeStage {
    std::string name;
    PlanMode mode;
    PlannerOptions options;
  };
  // A short AO (one outer iteration from the warm plan: tens of ms), then `mode` in full.
  static std::vector<AnytimeStage> anytime_stages(PlanMode mode, const PlannerOptions& options);
  // A newer ~eves estimate waits in the worker's queue (the rest of a replan is then moot).
  bool newer_trigger_waiting();
  // The mission stamped `mission_stamp` is still the running one (no new mission replaced it).
  bool still_running(const ros::Time& mission_stamp) const;
  Replan::Response replan(std::optional<EveSet> eves, const char* via);
  // A segment from the vehicle's actual state in `state` (resume.h), published when it is in time.
  Replan::Response replan_from_vehicle(const RelayState& state, const char* via);
  // The closed loop's trigger on a relay state: why to replan from the vehicle, or "".
  std::string closed_loop_reason(const RelayState& state);
  // The worker thread: runs the triggers of queue_, one at a time, at most one per min_interval_s.
  void work();
  void run_trigger(const TriggerQueue::Trigger& trigger);

  const ReplanSettings settings_;
  Defaults defaults_;
  Publish publish_;
  SolverSlots& solver_;
  std::mutex replan_mutex_;   // one replan at a time
  mutable std::mutex mutex_;  // guards the members below
  std::optional<RelayPlan> running_;
  std::optional<Mission> running_mission_;  // running_'s scenario and solver settings, as core types
  std::optional<RelayState> state_;
  MissionEstimate estimate_;
  std::optional<nav_msgs::Odometry> odom_;
  ros::Time odom_received_;  // when odom_ came (ros::Time::now() at receipt)
  // The closed loop's memory: the plan the trigger last saw, its shortfall then, and no trigger
  // before holdoff_until_s of that plan's clock.
  ros::Time loop_plan_stamp_;
  double loop_shortfall_base_ = 0.0;
  double loop_holdoff_until_s_ = 0.0;
  CallAdmission& admission_;
  // The worker's queue (under queue_mutex_): triggers from callbacks, so no spinner thread waits.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  TriggerQueue queue_;
  bool stopping_ = false;
  std::thread worker_;
  ros::ServiceServer service_;
  ros::Subscriber eves_sub_, state_sub_, odom_sub_;
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
