// planner_node's replanning (replanner.h).
#include "uav_relay_planner/ros/replanner.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/ros/conversions.h"
#include "uav_relay_planner/replan/splice.h"

namespace uav_relay_planner {
namespace ros_bridge {

ReplanSettings load_replan_settings(const ros::NodeHandle& pnh) {
  ReplanSettings s;
  pnh.param("replan_lead_time_s", s.lead_time_s, s.lead_time_s);
  pnh.param("replan_distance_m", s.distance_m, s.distance_m);
  pnh.param("replan_time_scale", s.time_scale, s.time_scale);
  auto require = [&](const char* name, double v, bool ok) {
    if (!ok) throw InputError(pnh.resolveName(name) + ": must be a finite number " +
                              (std::string(name) == "replan_lead_time_s" ? ">= 0" : "> 0") + " (got " +
                              format_number(v) + ")");
  };
  require("replan_lead_time_s", s.lead_time_s, std::isfinite(s.lead_time_s) && s.lead_time_s >= 0.0);
  require("replan_distance_m", s.distance_m, std::isfinite(s.distance_m) && s.distance_m > 0.0);
  require("replan_time_scale", s.time_scale, std::isfinite(s.time_scale) && s.time_scale > 0.0);
  pnh.param<std::string>("replan_mode", s.mode, s.mode);
  if (!s.mode.empty()) {
    try {
      parse_plan_mode(s.mode);
    } catch (const InputError& e) {
      throw InputError(pnh.resolveName("replan_mode") + ": " + e.what());
    }
  }
  return s;
}

double largest_eve_move_m(const std::vector<Vec3>& running, const std::vector<Vec3>& estimate) {
  if (running.size() != estimate.size()) return std::numeric_limits<double>::infinity();
  double largest = 0.0;
  for (size_t k = 0; k < running.size(); ++k)
    largest = std::max(largest, (running[k] - estimate[k]).head<2>().norm());
  return largest;
}

std::vector<Vec3> eves_from_msg(const EveEstimates& msg, const std::string& world_frame) {
  if (!msg.header.frame_id.empty() && msg.header.frame_id != world_frame)
    throw InputError("eves.header.frame_id: must be the world frame '" + world_frame + "' or empty (got '" +
                     msg.header.frame_id + "')");
  if (msg.positions.empty() || msg.positions.size() > static_cast<size_t>(kMaxEves))
    throw InputError("eves.positions: must list between 1 and " + std::to_string(kMaxEves) + " eavesdroppers (got " +
                     std::to_string(msg.positions.size()) + ")");
  if (!msg.uncertainty_radius_m.empty() && msg.uncertainty_radius_m.size() != msg.positions.size())
    throw InputError("eves.uncertainty_radius_m: must be empty or list one radius per position");
  std::vector<Vec3> eves;
  for (size_t k = 0; k < msg.positions.size(); ++k) {
    const Vec3 p = to_vec3(msg.positions[k]);
    if (!p.allFinite()) throw InputError("eves.positions[" + std::to_string(k) + "]: every coordinate must be finite");
    eves.push_back(p);
  }
  for (size_t k = 0; k < msg.uncertainty_radius_m.size(); ++k)
    if (!(std::isfinite(msg.uncertainty_radius_m[k]) && msg.uncertainty_radius_m[k] >= 0.0))
      throw InputError("eves.uncertainty_radius_m[" + std::to_string(k) + "]: must be a finite number >= 0");
  return eves;
}

Replanner::Replanner(ros::NodeHandle& pnh, ReplanSettings settings, std::string world_frame, Options options,
                     Publish publish, std::timed_mutex& solver)
    : settings_(settings),
      world_frame_(std::move(world_frame)),
      options_(std::move(options)),
      publish_(std::move(publish)),
      solver_(solver) {
  service_ = pnh.advertiseService("replan", &Replanner::on_replan, this);
  eves_sub_ = pnh.subscribe("eves", 10, &Replanner::on_eves, this);
  state_sub_ = pnh.subscribe("relay_state", 10, &Replanner::on_state, this);
}

void Replanner::set_running(const RelayPlan& plan) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = plan;
}

void Replanner::on_state(const RelayState& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = msg;
}

double Replanner::mission_time_now_s(const RelayPlan& running) const {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ && state_->plan_stamp == running.header.stamp && (now - state_->header.stamp).toSec() < 2.0)
    return state_->t_s + (now - state_->header.stamp).toSec() * state_->time_scale;
  return (now - running.header.stamp).toSec() * settings_.time_scale;
}

bool Replanner::on_replan(Replan::Request& req, Replan::Response& res) {
  try {
    std::vector<Vec3> eves;
    for (const auto& p : req.eves) eves.push_back(to_vec3(p));
    res = replan(std::move(eves), "service");
  } catch (const std::exception& e) {
    res = Replan::Response();
    res.message = std::string("internal error: ") + e.what();
    ROS_ERROR_STREAM("replan (service): " << res.message);
  }
  return true;
}

void Replanner::on_eves(const EveEstimates& msg) {
  try {
    std::vector<Vec3> eves = eves_from_msg(msg, world_frame_);
    std::vector<Vec3> running;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      estimate_ = eves;
      if (!running_) return;
      for (const auto& p : running_->eves) running.push_back(to_vec3(p));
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

Replan::Response Replanner::replan(std::vector<Vec3> eves, const char* via) {
  // One replan at a time, each from the newest running plan (a second trigger waits for the first).
  std::lock_guard<std::mutex> one_at_a_time(replan_mutex_);
  Replan::Response res;
  std::optional<RelayPlan> running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
    if (eves.empty() && estimate_) eves = *estimate_;
  }
  try {
    if (!running) throw InputError("no running mission: plan one first (~plan)");
    Scenario mission = scenario_from_msg(*running);
    if (!eves.empty()) mission.eves = eves;
    const Plan old = plan_from_msg(*running);
    const PlanMode mode = parse_plan_mode(settings_.mode.empty() ? running->mode : settings_.mode);
    const double now_s = mission_time_now_s(*running), splice_s = now_s + settings_.lead_time_s;
    const int kept = kept_slots_at(mission, splice_s,
                                   "splice (mission time " + format_number(now_s, 6) + " s + ~replan_lead_time_s)");
    std::unique_lock<std::timed_mutex> turn(solver_);
    const ReplanResult r = uav_relay_planner::replan(mission, old, kept, options_(), mode);
    turn.unlock();
    res.resumed_at_slot = kept + 1;
    res.splice_time_s = kept * mission.slot_s;
    res.old_plan_avg_secrecy_rate_bps_hz = r.old_plan.avg_secrecy_rate_bps_hz;
    res.old_plan_feasible = r.old_plan.feasible;
    res.plan = to_plan_msg(mission, r.mission, mode, running->header.frame_id, running->header.stamp);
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
    ROS_INFO("replan (%s): resumed at slot %d (t = %.2f s, now %.2f s), old plan %.6f bps/Hz on the new eves, "
             "replanned %.6f bps/Hz (%s), %s",
             via, res.resumed_at_slot, res.splice_time_s, now_s, res.old_plan_avg_secrecy_rate_bps_hz,
             r.mission.evaluation.avg_secrecy_rate_bps_hz, r.chosen.c_str(), res.success ? "published" : res.message.c_str());
  } catch (const InputError& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_STREAM("replan (" << via << "): rejected: " << res.message);
  }
  return res;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
