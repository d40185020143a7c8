// Replanning the running mission on the planner node: the ~replan service, the ~eves estimates
// and the relay's state (for the mission time). The node hands it every plan it publishes and a
// way to publish; the planning itself is the core's replan() (splice.h).
#pragma once

#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uav_relay_planner/EveEstimates.h"
#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/Replan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace ros_bridge {

struct ReplanSettings {
  double lead_time_s = 10.0;         // ~replan_lead_time_s: mission seconds from now to the splice;
                                     // the solve must end before it (else the replan is refused)
  double distance_m = 50.0;          // ~replan_distance_m: an ~eves estimate that moves an eve
                                     // farther than this replans
  double time_scale = 1.0;           // ~replan_time_scale: mission seconds per ROS second, used
                                     // when no relay state of the running plan is heard
  std::string mode;                  // ~replan_mode: "" = the running plan's mode; e.g. ao, which
                                     // is quicker than best (a replan must end before its splice)
};

// Reads the settings above from `pnh`; throws InputError naming the parameter.
ReplanSettings load_replan_settings(const ros::NodeHandle& pnh);

// Largest horizontal move between the running eves and an estimate [m]; infinite when their
// numbers differ (a new or lost eve always replans).
double largest_eve_move_m(const std::vector<Vec3>& running, const std::vector<Vec3>& estimate);

// The eves of an estimate, checked (frame, count, finite values, uncertainty list length).
std::vector<Vec3> eves_from_msg(const EveEstimates& msg, const std::string& world_frame);

class Replanner {
 public:
  using Publish = std::function<void(const RelayPlan&)>;
  using Options = std::function<PlannerOptions()>;
  // `solver` is the node's one-solve-at-a-time lock (MUMPS, planner_node.cpp).
  Replanner(ros::NodeHandle& pnh, ReplanSettings settings, std::string world_frame, Options options,
            Publish publish, std::timed_mutex& solver);

  // Every plan the node publishes becomes the running mission (a replan's too).
  void set_running(const RelayPlan& plan);

 private:
  bool on_replan(Replan::Request& req, Replan::Response& res);
  void on_eves(const EveEstimates& msg);
  void on_state(const RelayState& msg);
  // Mission time now [s]: from the relay's last state of the running plan, else from the clock.
  double mission_time_now_s(const RelayPlan& running) const;
  Replan::Response replan(std::vector<Vec3> eves, const char* via);

  const ReplanSettings settings_;
  const std::string world_frame_;
  Options options_;
  Publish publish_;
  std::timed_mutex& solver_;
  std::mutex replan_mutex_;   // one replan at a time
  mutable std::mutex mutex_;  // guards the three below
  std::optional<RelayPlan> running_;
  std::optional<RelayState> state_;
  std::optional<std::vector<Vec3>> estimate_;
  ros::ServiceServer service_;
  ros::Subscriber eves_sub_, state_sub_;
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
