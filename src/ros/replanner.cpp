// planner_node's replanning (replanner.h).
#include "uav_relay_planner/ros/replanner.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/flight/resume.h"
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
      throw e.from(pnh.resolveName("replan_mode"));
    }
  }
  pnh.param<std::string>("closed_loop_mode", s.closed_loop_mode, s.closed_loop_mode);
  if (!s.closed_loop_mode.empty()) {
    PlanMode mode;
    try {
      mode = parse_plan_mode(s.closed_loop_mode);
    } catch (const InputError& e) {
      throw e.from(pnh.resolveName("closed_loop_mode"));
    }
    require_plans_from_start(mode, pnh.resolveName("closed_loop_mode"), "plan a segment");
  }
  pnh.param<std::string>("odom_topic", s.odom_topic, s.odom_topic);
  pnh.param("closed_loop_tracking_error_m", s.closed_loop_error_m, s.closed_loop_error_m);
  pnh.param("closed_loop_shortfall_bits_per_hz", s.closed_loop_shortfall_bits_per_hz, s.closed_loop_shortfall_bits_per_hz);
  pnh.param("closed_loop_holdoff_s", s.closed_loop_holdoff_s, s.closed_loop_holdoff_s);
  pnh.param("closed_loop_lead_time_s", s.closed_loop_lead_time_s, s.closed_loop_lead_time_s);
  require("closed_loop_lead_time_s", s.closed_loop_lead_time_s,
          std::isfinite(s.closed_loop_lead_time_s) && s.closed_loop_lead_time_s >= 0.0, ">= 0");
  require("closed_loop_tracking_error_m", s.closed_loop_error_m,
          std::isfinite(s.closed_loop_error_m) && s.closed_loop_error_m >= 0.0, ">= 0 (0 = off)");
  require("closed_loop_shortfall_bits_per_hz", s.closed_loop_shortfall_bits_per_hz,
          std::isfinite(s.closed_loop_shortfall_bits_per_hz) && s.closed_loop_shortfall_bits_per_hz >= 0.0, ">= 0 (0 = off)");
  require("closed_loop_holdoff_s", s.closed_loop_holdoff_s,
          std::isfinite(s.closed_loop_holdoff_s) && s.closed_loop_holdoff_s >= 0.0, ">= 0");
  pnh.param("replan_min_interval_s", s.min_interval_s, s.min_interval_s);
  require("replan_min_interval_s", s.min_interval_s,
          std::isfinite(s.min_interval_s) && s.min_interval_s >= 0.0 && s.min_interval_s <= 3600.0,
          "in [0, 3600] (0 = no limit)");
  return s;
}

EveSet eves_of(const RelayPlan& plan) {
  EveSet set;
  for (const auto& p : plan.eves) set.eves.push_back(to_vec3(p));
  set.radius_m = plan.eve_uncertainty_radius_m;
  return set;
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
    throw InputError("eves.header.frame_id", "must be the world frame '" + world_frame + "' or empty (got '" +
                     msg.header.frame_id + "')");
  return eves_from_msg(msg.eves, msg.eve_uncertainty_radius_m, "eves");
}

Vec2 odom_velocity_mps(const nav_msgs::Odometry& msg, const std::string& world_frame) {
  const auto& v = msg.twist.twist.linear;
  Eigen::Vector3d twist(v.x, v.y, v.z);
  if (!twist.allFinite()) throw InputError("odom.twist.twist.linear", "every component must be finite");
  const std::string& child = msg.child_frame_id;
  if (child.empty() || child == world_frame) return twist.head<2>();
  if (!msg.header.frame_id.empty() && msg.header.frame_id != world_frame)
    throw InputError("odom.header.frame_id", "the pose must be in the world frame '" + world_frame + "' (got '" +
                     msg.header.frame_id + "')");
  const auto& o = msg.pose.pose.orientation;
  Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  if (!q.coeffs().allFinite() || q.norm() < 1e-6)
    throw InputError("odom.pose.pose.orientation", "must be a finite non-zero quaternion");
  return (q.normalized() * twist).head<2>();
}

bool continues_mission(const std::optional<RelayPlan>& running, const RelayPlan& next) {
  if (!running) return false;
  return next.header.stamp == running->header.stamp ||
         (!next.continues.isZero() && next.continues == running->header.stamp);
}

void MissionEstimate::on_plan(const std::optional<RelayPlan>& running, const RelayPlan& next) {
  if (!eves_) return;
  if (continues_mission(running, next) && mission_ == running->header.stamp) {
    mission_ = next.header.stamp;  // a segment's own stamp: the mission goes on under it
  } else {
    eves_.reset();
  }
}

bool MissionEstimate::on_estimate(const std::optional<RelayPlan>& running, const EveSet& eves) {
  if (!running) {
    eves_.reset();
    return false;
  }
  eves_ = eves;
  mission_ = running->header.stamp;
  return true;
}

std::optional<EveSet> MissionEstimate::of(const std::optional<RelayPlan>& running) const {
  if (!eves_ || !running || running->header.stamp != mission_) return std::nullopt;
  return eves_;
}

double mission_time_at_s(const ros::Time& now, const ros::Time& plan_stamp, const std::optional<RelayState>& state,
                         double time_scale) {
  if (state && state->plan_stamp == plan_stamp) {
    const double since_s = seconds_between(state->header.stamp, now);
    if (std::abs(since_s) < 2.0) return state->t_s + since_s * state->time_scale;
  }
  return seconds_between(plan_stamp, now) * time_scale;
}

double odom_age_s(const ros::Time& now, const ros::Time& stamp, const ros::Time& received) {
  double age_s = seconds_between(received, now);
  if (!stamp.isZero()) age_s = std::max(age_s, seconds_between(stamp, now));
  return age_s;
}

std::string odom_unusable(const nav_msgs::Odometry& msg) {
  const auto& v = msg.twist.twist.linear;
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    return "odom.twist.twist.linear: every component must be finite";
  const auto& o = msg.pose.pose.orientation;
  if (!msg.child_frame_id.empty() &&
      !(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z) && std::isfinite(o.w)))
    return "odom.pose.pose.orientation: must be finite (it turns the body-frame twist)";
  return "";
}

std::string velocity_off_path(const Vec2& measured, const Vec2& flown, const std::optional<double>& max_accel_mps2,
                              double slot_s) {
  if (!max_accel_mps2) return "";
  const double off = (measured - flown).norm(), allowed = 2.0 * *max_accel_mps2 * slot_s;
  if (off <= allowed) return "";
  return "the odometry velocity (" + format_number(measured.x(), 4) + ", " + format_number(measured.y(), 4) +
         ") m/s is " + format_number(off, 4) + " m/s off the plan's last kept move (" + format_number(flown.x(), 4) +
         ", " + format_number(flown.y(), 4) + ") m/s at the splice; under max_accel_mps2 " +
         format_number(*max_accel_mps2) + " the first hop can follow both only when they differ by at most "
         "2 max_accel_mps2 slot_s = " + format_number(allowed, 4) +
         " m/s, so no replan of this plan is feasible: replan from the vehicle (~replan from_vehicle) or plan anew "
         "from ENDPOINT_CURRENT";
}

int TriggerQueue::offer_eves(EveSet eves) {
  const int replaced = eves_ ? 1 : 0;
  superseded_ += replaced;
  eves_ = std::move(eves);
  return replaced;
}

void TriggerQueue::offer_from_vehicle() { from_vehicle_ = true; }

std::optional<TriggerQueue::Trigger> TriggerQueue::take() {
  Trigger t;
  if (eves_) {
    t.eves = std::move(eves_);
    t.superseded = superseded_;
    eves_.reset();
    superseded_ = 0;
  } else if (from_vehicle_) {
    t.from_vehicle = true;
    from_vehicle_ = false;
  } else {
    return std::nullopt;
  }
  return t;
}

Replanner::Replanner(ros::NodeHandle& pnh, ReplanSettings settings, Defaults defaults, Publish publish,
                     SolverSlots& solver, CallAdmission& admission)
    : settings_(std::move(settings)),
      defaults_(std::move(defaults)),
      publish_(std::move(publish)),
      solver_(solver),
      admission_(admission) {
  worker_ = std::thread([this] { work(); });
  service_ = pnh.advertiseService("replan", &Replanner::on_replan, this);
  eves_sub_ = pnh.subscribe("eves", 10, &Replanner::on_eves, this);
  state_sub_ = pnh.subscribe("relay_state", 10, &Replanner::on_state, this);
  if (!settings_.odom_topic.empty()) odom_sub_ = pnh.subscribe(settings_.odom_topic, 10, &Replanner::on_odom, this);
}

Replanner::~Replanner() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void Replanner::work() {
  using Clock = std::chrono::steady_clock;
  std::optional<Clock::time_point> last_start;
  const auto interval = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.min_interval_s));
  for (;;) {
    std::optional<TriggerQueue::Trigger> trigger;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      // The rate limit: triggers arriving meanwhile coalesce in the queue (the newest estimate wins).
      if (last_start) queue_cv_.wait_until(lock, *last_start + interval, [this] { return stopping_; });
      if (stopping_) return;
      trigger = queue_.take();
    }
    if (!trigger) continue;
    last_start = Clock::now();
    try {
      run_trigger(*trigger);
    } catch (const std::exception& e) {
      ROS_ERROR_STREAM("replan (worker): internal error: " << e.what());
    } catch (...) {
      ROS_ERROR_STREAM("replan (worker): internal error: unknown exception");
    }
  }
}

void Replanner::run_trigger(const TriggerQueue::Trigger& trigger) {
  if (trigger.from_vehicle) {
    std::optional<RelayState> state;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state = state_;  // the newest state: the vehicle has flown on since the trigger
    }
    if (state) replan_from_vehicle(*state, "closed loop");
    return;
  }
  // Against the plan running now: an earlier replan may have taken a nearby estimate already.
  EveSet running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!running_) return;
    running = eves_of(*running_);
  }
  const double moved = largest_eve_move_m(running, *trigger.eves);
  if (moved <= settings_.distance_m) {
    ROS_INFO("eves: the newest estimate is within %.1f m of the running plan's eves now: no replan", settings_.distance_m);
    return;
  }
  ROS_INFO("eve estimate moved %.1f m (threshold %.1f m): replanning on the newest estimate (%d older ones waiting "
           "were replaced by it)",
           moved, settings_.distance_m, trigger.superseded);
  replan(trigger.eves, "eves");
}

void Replanner::set_running(const RelayPlan& plan) {
  std::optional<Mission> mission;
  try {
    mission = mission_from_msg(plan);  // once, as core types: every replan starts from them
  } catch (const InputError& e) {
    ROS_ERROR_STREAM("replan: the published plan's scenario does not load, so it cannot be replanned: " << e.what());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  estimate_.on_plan(running_, plan);  // a new mission drops the last one's estimate
  running_ = plan;
  running_mission_ = std::move(mission);
}

void Replanner::on_state(const RelayState& msg) {
  std::string reason;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = msg;
    reason = closed_loop_reason(msg);
  }
  if (reason.empty()) return;
  ROS_INFO_STREAM("closed loop: " << reason << ": replanning from the vehicle");
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.offer_from_vehicle();
  }
  queue_cv_.notify_one();
}

std::string Replanner::closed_loop_reason(const RelayState& st) {
  // mutex_ is held. Only the vehicle of the running plan, while it flies it.
  if (!running_ || st.mode != "vehicle" || st.plan_stamp != running_->header.stamp || st.finished) return "";
  if (st.plan_stamp != loop_plan_stamp_) {  // a new plan: its own shortfall base and holdoff
    loop_plan_stamp_ = st.plan_stamp;
    loop_shortfall_base_ = st.bob_shortfall_bits_per_hz;
    loop_holdoff_until_s_ = st.t_s + settings_.closed_loop_holdoff_s;
  }
  if (st.t_s < loop_holdoff_until_s_) return "";
  std::string why;
  const double shortfall = st.bob_shortfall_bits_per_hz - loop_shortfall_base_;
  if (settings_.closed_loop_error_m > 0.0 && st.tracking_error_m > settings_.closed_loop_error_m)
    why = "tracking error " + format_number(st.tracking_error_m, 4) + " m > ~closed_loop_tracking_error_m " +
          format_number(settings_.closed_loop_error_m);
  else if (settings_.closed_loop_shortfall_bits_per_hz > 0.0 && shortfall > settings_.closed_loop_shortfall_bits_per_hz)
    why = "Bob's shortfall grew " + format_number(shortfall, 4) + " bits/Hz > ~closed_loop_shortfall_bits_per_hz " +
          format_number(settings_.closed_loop_shortfall_bits_per_hz);
  if (!why.empty()) loop_holdoff_until_s_ = st.t_s + settings_.closed_loop_holdoff_s;  // once per holdoff
  return why;
}

void Replanner::on_odom(const nav_msgs::Odometry& msg) {
  const std::string unusable = odom_unusable(msg);
  if (!unusable.empty()) {  // dropped: the last good message stays
    ROS_WARN_THROTTLE(10.0, "odometry on %s dropped: %s", settings_.odom_topic.c_str(), unusable.c_str());
    return;
  }
  const ros::Time received = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  odom_ = msg;
  odom_received_ = received;
}

double Replanner::mission_time_now_s(const RelayPlan& running) const {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  return mission_time_at_s(now, running.header.stamp, state_, settings_.time_scale);
}

std::optional<Vec2> Replanner::measured_velocity_mps(double max_speed_mps) const {
  std::optional<nav_msgs::Odometry> odom;
  ros::Time received;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    odom = odom_;
    received = odom_received_;
  }
  if (!odom) return std::nullopt;
  const double age_s = odom_age_s(ros::Time::now(), odom->header.stamp, received);
  if (age_s > settings_.odom_timeout_s) {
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
  std::optional<Mission> running_mission;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
    running_mission = running_mission_;
  }
  if (!running || !running_mission) return std::nullopt;
  try {
    const Scenario& mission = running_mission->scenario;
    const double flown_slots = std::floor(mission_time_now_s(*running) / mission.slot_s);
    if (!(flown_slots >= 1.0 && flown_slots <= mission.slots() - 2.0)) return std::nullopt;  // not flying it
    return state_after(mission, plan_from_msg(*running), static_cast<int>(flown_slots)).velocity_mps;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

bool Replanner::on_replan(Replan::Request& req, Replan::Response& res) {
  try {
    const CallAdmission::Place place(admission_);  // a replan holds its thread like a plan
    if (!place.admitted()) {
      res = Replan::Response();
      res.message = place.busy_message();
      ROS_WARN_STREAM("replan (service): " << res.message);
      return true;
    }
    if (req.from_vehicle) {
      if (!req.eves.empty() || !req.eve_uncertainty_radius_m.empty())
        throw InputError("replan.eves", "must be empty with from_vehicle (a segment keeps the running plan's eves)");
      std::optional<RelayState> state;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        state = state_;
      }
      if (!state) throw InputError("replan.from_vehicle", "no relay_state heard yet (relay_sim's ~state, remapped to ~relay_state)");
      res = replan_from_vehicle(*state, "service");
      return true;
    }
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
      if (!estimate_.on_estimate(running_, eves)) {
        ROS_WARN_THROTTLE(10.0, "eves: estimate not kept: no mission runs (an estimate belongs to the running "
                                "mission; send it after ~plan_relay)");
        return;
      }
      running = eves_of(*running_);
    }
    if (largest_eve_move_m(running, eves) <= settings_.distance_m) return;
    int replaced = 0;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      replaced = queue_.offer_eves(std::move(eves));
    }
    queue_cv_.notify_one();
    if (replaced)
      ROS_INFO_THROTTLE(1.0, "eves: a newer estimate replaces the one waiting for a replan (the newest wins)");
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
  std::optional<Mission> running_mission;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
    running_mission = running_mission_;
    if (!eves) eves = estimate_.of(running_);  // only the running mission's own estimate
  }
  try {
    if (!running || !running_mission) throw InputError("no running mission: plan one first (~plan_relay)");
    // The running mission whole: every key and solver setting its request set (not the node's).
    Scenario mission = running_mission->scenario;
    const PlannerOptions& options = running_mission->options;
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
    if (velocity) {  // a measured velocity the kept path cannot turn into: say so rather than solve
      const std::string off = velocity_off_path(*velocity, state_after(mission, old, kept).velocity_mps,
                                                mission.max_accel_mps2, mission.slot_s);
      if (!off.empty()) throw InputError(off);
    }
    // Anytime: a short AO first (published at once), then the full mode, published only when it
    // is better for the same splice and still ahead of it (anytime_stages).
    std::optional<double> published_rate;  // the guaranteed rate last published for this splice
    std::string stages_said;
    for (const AnytimeStage& stage : anytime_stages(mode, options)) {
      if (published_rate && newer_trigger_waiting()) {
        stages_said += "; " + stage.name + " skipped (a newer estimate is waiting)";
        break;
      }
      std::unique_lock<SolverSlots> turn(solver_);
      const ReplanResult r = uav_relay_planner::replan(mission, old, kept, stage.options, stage.mode, {}, velocity);
      turn.unlock();
      Replan::Response stage_res;
      stage_res.resumed_at_slot = kept + 1;
      stage_res.old_plan_avg_secrecy_rate_bps_hz = r.old_plan.avg_secrecy_rate_bps_hz;
      stage_res.old_plan_avg_guaranteed_secrecy_rate_bps_hz = r.old_plan.avg_guaranteed_secrecy_rate_bps_hz;
      stage_res.old_plan_feasible = r.old_plan.feasible;
      stage_res.plan = to_plan_msg(mission, options, r.mission, mode, running->header.frame_id, running->header.stamp);
      // The switch: where both plans are at the last kept slot's waypoint (replay.h), so no jump.
      stage_res.plan.valid_from_s = slot_time(stage_res.plan, kept - 1) + climb_s;
      stage_res.plan.plan_stage = published_rate ? "improved" : "first";
      stage_res.splice_time_s = stage_res.plan.valid_from_s;
      stage_res.message = to_string(r.mission.status) + ": " + r.mission.message;
      const double done_s = mission_time_now_s(*running);
      const double rate = r.mission.evaluation.avg_guaranteed_secrecy_rate_bps_hz;
      std::string outcome;
      if (!r.mission.success()) {
        outcome = "not feasible";
      } else if (done_s > stage_res.splice_time_s) {
        // The UAV is past the splice already: switching now would make it jump.
        outcome = "ended after the splice";
        if (!published_rate)
          stage_res.message = "the replan ended at mission time " + format_number(done_s, 6) + " s, after the splice at " +
                              format_number(stage_res.splice_time_s, 6) + " s; raise ~replan_lead_time_s (" +
                              format_number(settings_.lead_time_s) + ")";
      } else if (published_rate && !(rate > *published_rate + 1e-9 * std::abs(*published_rate))) {
        outcome = "no better";
      } else if (!still_running(running->header.stamp)) {
        // A new mission was published meanwhile: this replan belongs to the one it replaced.
        outcome = "dropped: a new mission runs now";
        if (!published_rate) stage_res.message = "the mission was replaced by a new one while it was replanned";
        stages_said += (stages_said.empty() ? "" : "; ") + stage.name + " (" + outcome + ")";
        if (!published_rate) res = std::move(stage_res);
        break;
      } else {
        stage_res.success = true;
        publish_(stage_res.plan);
        published_rate = rate;
        outcome = "published as " + stage_res.plan.plan_stage;
      }
      stages_said += (stages_said.empty() ? "" : "; ") + stage.name + " " +
                     format_number(r.mission.evaluation.avg_secrecy_rate_bps_hz, 6) + " (" + r.chosen + ", " + outcome + ")";
      ROS_INFO("replan (%s, stage %s): resumed at slot %d (switch at t = %.2f s, now %.2f s, done %.2f s), velocity from "
               "%s, old plan %.6f bps/Hz on the new eves, replanned %.6f bps/Hz (%s), %s",
               via, stage.name.c_str(), stage_res.resumed_at_slot, stage_res.splice_time_s, now_s, done_s,
               velocity ? "odometry" : "the plan", stage_res.old_plan_avg_secrecy_rate_bps_hz,
               r.mission.evaluation.avg_secrecy_rate_bps_hz, r.chosen.c_str(), outcome.c_str());
      // The answer: the last plan published, else the first stage's failure.
      if (stage_res.success || !published_rate) res = std::move(stage_res);
    }
    res.message += " [anytime: " + stages_said + "]";
  } catch (const InputError& e) {
    res = Replan::Response();
    res.success = false;
    res.message = e.what();
    ROS_WARN_STREAM("replan (" << via << "): rejected: " << res.message);
  }
  return res;
}

std::vector<Replanner::AnytimeStage> Replanner::anytime_stages(PlanMode mode, const PlannerOptions& options) {
  AnytimeStage first{"first (ao, 1 outer iteration)", PlanMode::kAlternating, options};
  first.options.max_outer_iterations = 1;  // one power and one trajectory step from the warm plan
  return {first, AnytimeStage{to_string(mode), mode, options}};
}

bool Replanner::still_running(const ros::Time& mission_stamp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ && running_->header.stamp == mission_stamp;
}

bool Replanner::newer_trigger_waiting() {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return queue_.has_eves();
}

Replan::Response Replanner::replan_from_vehicle(const RelayState& st, const char* via) {
  std::lock_guard<std::mutex> one_at_a_time(replan_mutex_);
  Replan::Response res;
  std::optional<RelayPlan> running;
  std::optional<Mission> running_mission;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running = running_;
    running_mission = running_mission_;
  }
  try {
    if (!running || !running_mission) throw InputError("no running mission: plan one first (~plan_relay)");
    if (st.mode != "vehicle")
      throw InputError("relay_state.mode", "a replan from the vehicle needs the vehicle's state (relay_sim ~mode vehicle; got '" +
                       st.mode + "')");
    if (st.plan_stamp != running->header.stamp)
      throw InputError("relay_state.plan_stamp", "the vehicle flies another plan than the running one (a segment waiting "
                       "for its start, or a new mission); try again when it flies the running plan");
    const Scenario& mission = running_mission->scenario;
    const PlannerOptions& options = running_mission->options;
    const Plan old = plan_from_msg(*running);
    const FlightReference reference(mission, old);
    const std::string& as_replan = settings_.mode.empty() ? running->mode : settings_.mode;
    const PlanMode mode = parse_plan_mode(settings_.closed_loop_mode.empty() ? as_replan : settings_.closed_loop_mode);
    const double scale = st.time_scale > 0.0 ? st.time_scale : settings_.time_scale;
    auto flight_time_now = [&] { return st.t_s + seconds_between(st.header.stamp, ros::Time::now()) * scale; };
    const double now_s = flight_time_now();
    const int kept = slots_over_at(mission, reference, now_s + settings_.closed_loop_lead_time_s,
                                   "splice (flight time " + format_number(now_s, 6) + " s + ~closed_loop_lead_time_s)");
    InformationSoFar realized;
    realized.received = st.plan_realized_received;
    realized.delivered = st.plan_realized_delivered;
    realized.eve = st.plan_realized_eve_information;
    if (realized.eve.size() != mission.eves.size())
      throw InputError("relay_state.plan_realized_eve_information", "must have one entry per eve of the running plan (" +
                       std::to_string(mission.eves.size()) + ", got " + std::to_string(realized.eve.size()) + ")");
    const VehicleFix fix = predict_fix(mission, old, reference, kept, st.t_s, Vec2(st.position.x, st.position.y),
                                       Vec2(st.velocity_mps.x, st.velocity_mps.y), realized);
    std::unique_lock<SolverSlots> turn(solver_);
    const ResumeResult r = resume_from_vehicle(mission, old, kept, fix, options, mode);
    turn.unlock();
    const double start_s = segment_start_s(reference, kept);
    const Evaluation old_eval = evaluate(mission, old);
    res.old_plan_avg_secrecy_rate_bps_hz = old_eval.avg_secrecy_rate_bps_hz;
    res.old_plan_avg_guaranteed_secrecy_rate_bps_hz = old_eval.avg_guaranteed_secrecy_rate_bps_hz;
    res.old_plan_feasible = old_eval.feasible;
    res.resumed_at_slot = r.kept_slots + 1;
    res.splice_time_s = start_s;
    res.plan = to_plan_msg(r.segment, options, r.plan, mode, running->header.frame_id,
                           running->header.stamp + ros::Duration(start_s / scale));
    res.plan.continues = running->header.stamp;
    res.plan.plan_stage = "segment";
    res.message = to_string(r.plan.status) + ": " + r.plan.message;
    const double done_s = flight_time_now();
    if (!r.plan.success()) {
      res.success = false;
    } else if (!r.worth_switching()) {
      res.success = false;  // the message says: keeping the old plan promises more
    } else if (done_s > start_s) {
      res.success = false;
      res.message = "the replan from the vehicle ended at flight time " + format_number(done_s, 6) +
                    " s, after the segment's start at " + format_number(start_s, 6) + " s; raise ~closed_loop_lead_time_s (" +
                    format_number(settings_.closed_loop_lead_time_s) + ")";
    } else {
      res.success = true;
      publish_(res.plan);
    }
    ROS_INFO("replan from the vehicle (%s): off its reference by %.1f m, segment from slot %d at flight time %.2f s "
             "(now %.2f s), %.6f bps/Hz over the segment (%s), %s",
             via, st.tracking_error_m, res.resumed_at_slot, start_s, now_s, r.plan.evaluation.avg_secrecy_rate_bps_hz,
             r.chosen.c_str(), res.success ? "published" : res.message.c_str());
  } catch (const InputError& e) {
    res.success = false;
    res.message = e.what();
    ROS_WARN_STREAM("replan from the vehicle (" << via << "): rejected: " << res.message);
  }
  return res;
}

}  // namespace ros_bridge
}  // namespace uav_relay_planner
