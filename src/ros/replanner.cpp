// planner_node's replanning (replanner.h).
#include "uav_relay_planner/ros/replanner.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/ros/replay.h"

namespace uav_relay_planner {
namespace ros_bridge {

ReplanSettings load_replan_settings(const ros::NodeHandle& pnh) {
  ReplanSettings s;
  pnh.param("replan_lead_time_s", s.lead_time_s, s.lead_time_s);
  pnh.param("replan_distance_m", s.distance_m, s.distance_m);
  pnh.param("replan_time_scale", s.time_scale, s.time_scale);
  pnh.param("odom_timeout_s", s.odom_timeout_s, s.odom_timeout_s);
  auto require = [&](const char* name, double v, bool ok, const char* rule) {
    if (!ok) throw InputError(pnh.resolveName(name) + ": must be a finite number " + rule + " (got " + format_number(v) + ")");
  };
  require("replan_lead_time_s", s.lead_time_s, std::isfinite(s.lead_time_s) && s.lead_time_s >= 0.0, ">= 0");
  require("replan_distance_m", s.distance_m, std::isfinite(s.distance_m) && s.distance_m > 0.0, "> 0");
  require("replan_time_scale", s.time_scale, std::isfinite(s.time_scale) && s.time_scale > 0.0, "> 0");
  require("odom_timeout_s", s.odom_timeout_s, std::isfinite(s.odom_timeout_s) && s.odom_timeout_s > 0.0, "> 0");
  pnh.param<std::string>("replan_mode", s.mode, s.mode);
  if (!s.mode.empty()) {
    try {
      parse_plan_mode(s.mode);
    } catch (const InputError& e) {
      throw InputError(pnh.resolveName("replan_mode") + ": " + e.what());
    }
  }
  pnh.param<std::string>("odom_topic", s.odom_topic, s.odom_topic);
  return s;
}

double largest_eve_move_m(const EveSet& running, const EveSet& estimate) {
  if (running.eves.size() != estimate.eves.size()) return std::numeric_limits<double>::infinity();
  auto radius = [](const EveSet& e, size_t k) { return k < e.radius_m.size() ? e.radius_m[k] : 0.0; };
  double largest = 0.0;
  for (size_t k = 0; k < running.eves.size(); ++k) {
    largest = std::max(largest, (running.eves[k] - estimate.eves[k]).head<2>().norm());
    largest = std::max(largest, std::abs(radius(running, k) - radius(estimate, k)));
  }
  return largest;
}

EveSet eves_from_msg(const std::vector<geometry_msgs::Point>& eves, const std::vector<double>& radius_m,
                     const std::string& where) {
  if (eves.empty() || eves.size() > static_cast<size_t>(kMaxEves))
    throw InputError(where + ".eves: must list between 1 and " + std::to_string(kMaxEves) + " eavesdroppers (got " +
                     std::to_string(eves.size()) + ")");
  if (!radius_m.empty() && radius_m.size() != eves.size())
    throw InputError(where + ".eve_uncertainty_radius_m: must be empty or have one radius per eve (got " +
                     std::to_string(radius_m.size()) + " for " + std::to_string(eves.size()) + " eves)");
  EveSet set;
  for (size_t k = 0; k < eves.size(); ++k) {
    const Vec3 p = to_vec3(eves[k]);
    if (!p.allFinite()) throw InputError(where + ".eves[" + std::to_string(k) + "]: every coordinate must be finite");
    set.eves.push_back(p);
  }
  for (size_t k = 0; k < radius_m.size(); ++k)
    if (!(std::isfinite(radius_m[k]) && radius_m[k] >= 0.0 && radius_m[k] <= kMaxEveUncertainty_m))
      throw InputError(where + ".eve_uncertainty_radius_m[" + std::to_string(k) + "]: must be a finite number in [0, " +
                       format_number(kMaxEveUncertainty_m) + "] m (got " + format_number(radius_m[k]) + ")");
  set.radius_m = radius_m;
  return set;
}

EveSet eves_from_msg(const EveEstimates& msg, const std::string& world_frame) {
  if (!msg.header.frame_id.empty() && msg.header.frame_id != world_frame)
    throw InputError("eves.header.frame_id: must be the world frame '" + world_frame + "' or empty (got '" +
                     msg.header.frame_id + "')");
  return eves_from_msg(msg.eves, msg.eve_uncertainty_radius_m, "eves");
}

Vec2 odom_velocity_mps(const nav_msgs::Odometry& msg, const std::string& world_frame) {
  const auto& v = msg.twist.twist.linear;
  Eigen::Vector3d twist(v.x, v.y, v.z);
  if (!twist.allFinite()) throw InputError("odom.twist.twist.linear: every component must be finite");
  const std::string& child = msg.child_frame_id;
  if (child.empty() || child == world_frame) return twist.head<2>();
  if (!msg.header.frame_id.empty() && msg.header.frame_id != world_frame)
    throw InputError("odom.header.frame_id: the pose must be in the world frame '" + world_frame + "' (got '" +
                     msg.header.frame_id + "')");
  const auto& o = msg.pose.pose.orientation;
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  if (!q.coeffs().allFinite() || q.norm() < 1e-6)
    throw InputError("odom.pose.pose.orientation: must be a finite non-zero quaternion");
  return (q.normalized() * twist).head<2>();
}

Replanner::Replanner(ros::NodeHandle& pnh, ReplanSettings settings, Defaults defaults, Publish publish,
                     std::timed_mutex& solver)
    : settings_(std::move(settings)), defaults_(std::move(defaults)), publish_(std::move(publish)), solver_(solver) {
  service_ = pnh.advertiseService("replan", &Replanner::on_replan, this);
  eves_sub_ = pnh.subscribe("eves", 10, &Replanner::on_eves, this);
  state_sub_ = pnh.subscribe("relay_state", 10, &Replanner::on_state, this);
  if (!settings_.odom_topic.empty()) odom_sub_ = pnh.subscribe(settings_.odom_topic, 10, &Replanner::on_odom, this);
}

void Replanner::set_running(const RelayPlan& plan) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = plan;
}

void Replanner::on_state(const RelayState& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = msg;
}

void Replanner::on_odom(const nav_msgs::Odometry& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  odom_ = msg;
}

double Replanner::mission_time_now_s(const RelayPlan& running) const {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ && state_->plan_stamp == running.header.stamp && (now - state_->header.stamp).toSec() < 2.0)
    return state_->t_s + (now - state_->header.stamp).toSec() * state_->time_scale;
  return (now - running.header.stamp).toSec() * settings_.time_scale;
}

std::optional<Vec2> Replanner::measured_velocity_mps(double max_speed_mps) const {
  std::optional<nav_msgs::Odometry> odom;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    odom = odom_;
  }
  if (!odom) return std::nullopt;
  const double age_s = (ros::Time::now() - odom->header.stamp).toSec();
  if (!odom->header.stamp.isZero() && age_s > settings_.odom_timeout_s) {
    ROS_WARN_THROTTLE(10.0, "replan: odometry on %s is %.1f s old (~odom_timeout_s %g): velocity from the plan",
                      settings_.odom_topic.c_str(), age_s, settings_.odom_timeout_s);
    return std::nullopt;
  }
  Vec2 v = odom_velocity_mps(*odom, defaults_().world_frame);
  // A measurement a little above the speed limit (noise) must not refuse the replan.
  if (v.norm() > max_speed_mps) v *= max_speed_mps / v.norm();
  return v;
}

std::optional<Vec2> Replanner::current_velocity_mps(double max_speed_mps) const {
  if (std::optional<Vec2> measured = measured_velocity_mps(max_speed_mps)) return measured;
  std::optional<RelayPlan> running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
  }
  if (!running) return std::nullopt;
  try {
    const Scenario mission = scenario_from_msg(*running);
    const double flown_slots = std::floor(mission_time_now_s(*running) / mission.slot_s);
    if (!(flown_slots >= 1.0 && flown_slots <= mission.slots() - 2.0)) return std::nullopt;  // not flying it
    return state_after(mission, plan_from_msg(*running), static_cast<int>(flown_slots)).velocity_mps;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

bool Replanner::on_replan(Replan::Request& req, Replan::Response& res) {
  try {
    std::optional<EveSet> eves;
    if (!req.eves.empty() || !req.eve_uncertainty_radius_m.empty())
      eves = eves_from_msg(req.eves, req.eve_uncertainty_radius_m, "replan");
    res = replan(std::move(eves), "service");
  } catch (const InputError& e) {
    res = Replan::Response();
    res.message = e.what();
    ROS_WARN_STREAM("replan (service): rejected: " << res.message);
  } catch (const std::exception& e) {
    res = Replan::Response();
    res.message = std::string("internal error: ") + e.what();
    ROS_ERROR_STREAM("replan (service): " << res.message);
  }
  return true;
}

void Replanner::on_eves(const EveEstimates& msg) {
  try {
    EveSet eves = eves_from_msg(msg, defaults_().world_frame);
    EveSet running;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      estimate_ = eves;
      if (!running_) return;
      for (const auto& p : running_->eves) running.eves.push_back(to_vec3(p));
      running.radius_m = running_->eve_uncertainty_radius_m;
    }
    const double moved = largest_eve_move_m(running, eves);
    if (moved <= settings_.distance_m) return;
    ROS_INFO("eve estimate moved %.1f m (threshold %.1f m): replanning", moved, settings_.distance_m);
    replan(std::move(eves), "eves");
  } catch (const InputError& e) {
    ROS_WARN_STREAM("eves: estimate ignored: " << e.what());
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("eves: internal error: " << e.what());
  }
}

Replan::Response Replanner::replan(std::optional<EveSet> eves, const char* via) {
  // One replan at a time, each from the newest running plan (a second trigger waits for the first).
  std::lock_guard<std::mutex> one_at_a_time(replan_mutex_);
  Replan::Response res;
  std::optional<RelayPlan> running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
    if (!eves && estimate_) eves = estimate_;
  }
  try {
    if (!running) throw InputError("no running mission: plan one first (~plan_relay)");
    const NodeDefaults defaults = defaults_();  // re-read per replan, as per request
    Scenario mission = scenario_from_msg(*running);
    if (eves) {
      mission.eves = eves->eves;
      mission.eve_uncertainty_m = eves->radius_m;
    }
    const Plan old = plan_from_msg(*running);
    const PlanMode mode = parse_plan_mode(settings_.mode.empty() ? running->mode : settings_.mode);
    const double now_s = mission_time_now_s(*running), splice_s = now_s + settings_.lead_time_s;
    // A mission that climbs first (vehicle.start_altitude_m) starts its slots climb_s later on the
    // flight clock (flight/reference.h): the slots are counted after the climb.
    const double climb_s = mission.vehicle.start_altitude_m ? FlightReference(mission, old).climb_s() : 0.0;
    const int kept = kept_slots_at(mission, splice_s - climb_s,
                                   "splice (mission time " + format_number(now_s, 6) + " s + ~replan_lead_time_s)");
    const std::optional<Vec2> velocity = measured_velocity_mps(mission.max_speed_mps);
    std::unique_lock<std::timed_mutex> turn(solver_);
    const ReplanResult r = uav_relay_planner::replan(mission, old, kept, defaults.options, mode, {}, velocity);
    turn.unlock();
    res.resumed_at_slot = kept + 1;
    res.old_plan_avg_secrecy_rate_bps_hz = r.old_plan.avg_secrecy_rate_bps_hz;
    res.old_plan_avg_guaranteed_secrecy_rate_bps_hz = r.old_plan.avg_guaranteed_secrecy_rate_bps_hz;
    res.old_plan_feasible = r.old_plan.feasible;
    res.plan = to_plan_msg(mission, r.mission, mode, running->header.frame_id, running->header.stamp);
    // The switch: where both plans are at the last kept slot's waypoint (replay.h), so no jump.
    res.plan.valid_from_s = slot_time(res.plan, kept - 1) + climb_s;
    res.splice_time_s = res.plan.valid_from_s;
    res.message = to_string(r.mission.status) + ": " + r.mission.message;
    const double done_s = mission_time_now_s(*running);
    if (!r.mission.success()) {
      res.success = false;
    } else if (done_s > res.splice_time_s) {
      // The UAV is past the splice already: switching now would make it jump.
      res.success = false;
      res.message = "the replan ended at mission time " + format_number(done_s, 6) + " s, after the splice at " +
                    format_number(res.splice_time_s, 6) + " s; raise ~replan_lead_time_s (" +
                    format_number(settings_.lead_time_s) + ")";
    } else {
      res.success = true;
      publish_(res.plan);
    }
    ROS_INFO("replan (%s): resumed at slot %d (switch at t = %.2f s, now %.2f s), velocity from %s, old plan %.6f "
             "bps/Hz on the new eves, replanned %.6f bps/Hz (%s), %s",
             via, res.resumed_at_slot, res.splice_time_s, now_s, velocity ? "odometry" : "the plan",
             res.old_plan_avg_secrecy_rate_bps_hz, r.mission.evaluation.avg_secrecy_rate_bps_hz, r.chosen.c_str(),
             res.success ? "published" : res.message.c_str());
  } catch (const InputError& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_STREAM("replan (" << via << "): rejected: " << res.message);
  }
  return res;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
