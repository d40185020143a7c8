// relay_sim's vehicle mode: the core's simulated vehicle (flight/vehicle_sim.h) flying the running
// plan's flight reference on replay.h's mission clock, with the realized secrecy so far.
// Header-only, no node handle needed (testable without a master).
//
// Mission time t = (now - plan stamp) * time_scale (the replay's clock, not clamped at the end:
// the reference lasts a slot longer than the replayed waypoints). A plan of the same mission (a
// replan: same stamp) swaps the reference under the vehicle, which flies on from where it is;
// the realized information is recomputed for the new plan from the whole flown track, so the
// kept slots count as flown. A plan of another mission (another stamp) is a new flight: the
// vehicle is put on its reference at t, with that plan's limits and a fresh wind (as the replay
// restarts), and the track restarts. A segment (plan.continues = the running plan's stamp: a
// closed-loop replan from the vehicle's actual state, flight/resume.h) continues the flight on
// its own clock: the vehicle flies on from where it is onto the segment's reference, which starts
// there, and the mission's totals (realized and planned secrecy, shortfall, energy, worst error)
// carry on; the realized chains of the segment start from its carried state.
// RelayState's clock (t_s, mission_time, finished) and schedule (slot, powers, rates) are the flight
// clock's: slot n's schedule in its window [slot_window_start_s(n), + slot_s).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "uav_relay_planner/RelayPlan.h"
#include "uav_relay_planner/RelayState.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/ros/conversions.h"

namespace uav_relay_planner {
namespace ros_bridge {

class VehicleFlight {
 public:
  VehicleFlight(const TrackingParams& tracking, const WindParams& wind) : tracking_(tracking), wind_(wind) {}

  // Flies to mission time t_s of `plan` (the replay's running plan) and fills the vehicle part of
  // `s`. Throws InputError (reference_from_msg's) for a plan without a reference.
  void fly(const RelayPlan::ConstPtr& plan, double t_s, RelayState& s) {
    if (plan != plan_) switch_to(plan, t_s);
    if (t_s > t_s_) {
      const Vec3 p0 = sim_->state().position_m;
      const double power0_w = power_now_w();
      const VehicleState& now = sim_->step(t_s - t_s_, t_s_);
      links_->add(t_s_, p0, t_s, now.position_m);
      energy_j_ += 0.5 * (power0_w + power_now_w()) * (t_s - t_s_);  // trapezoid
      track_.emplace_back(t_s, now.position_m);
      t_s_ = t_s;
    }
    fill(s);
  }

  // The clock went backwards (relay_sim restarts the mission): forget the running plan.
  void reset() { plan_.reset(); }

 private:
  void switch_to(const RelayPlan::ConstPtr& plan, double t_s) {
    const bool same_mission = plan_ && plan->header.stamp == plan_->header.stamp;
    const bool segment = plan_ && !same_mission && !plan->continues.isZero() && plan->continues == plan_->header.stamp;
    if (segment) {  // the totals so far become the mission's base
      Totals so_far = totals();
      base_ = so_far;
    } else if (!same_mission) {
      base_ = Totals();
    }
    scenario_ = scenario_from_msg(*plan);
    plan_core_ = plan_from_msg(*plan);
    reference_ = reference_from_msg(*plan, scenario_);  // the scenario parsed once
    samples_ = sample_reference(scenario_, reference_);
    if (same_mission) {
      sim_->set_reference(reference_, 0.0);  // the vehicle and the wind fly on
    } else if (segment) {  // the vehicle and the wind fly on, on the segment's clock
      const VehicleState v = sim_->state();
      sim_->set_reference(reference_, 0.0);
      sim_->reset(t_s, v.position_m, v.velocity_mps);
    } else {  // a new flight: the vehicle on the new reference, its own limits and wind
      sim_ = std::make_unique<VehicleSim>(scenario_, reference_, tracking_, wind_);
      sim_->reset_on_reference(t_s);
    }
    if (!same_mission) {
      track_.assign(1, {t_s, sim_->state().position_m});
      t_s_ = t_s;
    }
    if (!same_mission && !segment) {
      max_error_m_ = 0.0;
      energy_j_ = 0.0;
    }
    links_ = std::make_unique<RealizedLinks>(scenario_, plan_core_, reference_);
    for (std::size_t i = 1; i < track_.size(); ++i)
      links_->add(track_[i - 1].first, track_[i - 1].second, track_[i].first, track_[i].second);
    plan_ = plan;
  }

  double power_now_w() const { return propulsion_power_w(scenario_, sim_->state()); }

  void fill(RelayState& s) {
    const VehicleState& v = sim_->state();
    s.propulsion_power_w = power_now_w();
    s.energy_used_j = energy_j_;
    s.planned_energy_j = plan_->propulsion_energy_j;
    s.mode = "vehicle";
    // The flight clock and its slot windows (flight/reference.h), not the replay's.
    const double duration = reference_.duration_s();
    s.t_s = std::min(t_s_, duration);
    s.mission_time = plan_->header.stamp + ros::Duration(s.t_s);
    s.finished = t_s_ >= duration;
    const int slots = static_cast<int>(plan_->positions.size());
    const int n = static_cast<int>(std::floor((t_s_ - reference_.slot_window_start_s(0)) / scenario_.slot_s));
    const bool communicating = n >= 0 && n < slots;
    s.slot = std::clamp(n, 0, slots - 1);
    auto at = [&](const std::vector<double>& x) {
      return communicating && static_cast<std::size_t>(n) < x.size() ? x[n] : 0.0;
    };
    s.source_power_w = at(plan_->source_power_w);
    s.relay_power_w = at(plan_->relay_power_w);
    s.rate_relay = at(plan_->rate_relay);
    s.rate_bob = at(plan_->rate_bob);
    s.rate_eve = at(plan_->rate_eve);
    s.secrecy_rate_bps_hz = s.rate_bob - s.rate_eve;
    // The same powers from where the vehicle actually is.
    const double g0 = scenario_.ref_snr();
    auto rate_at = [&](const Vec3& node, double power_w) {
      return link_rate(power_w, g0, (v.position_m - node).squaredNorm());
    };
    s.realized_rate_relay = rate_at(scenario_.alice, s.source_power_w);
    s.realized_rate_bob = rate_at(scenario_.bob, s.relay_power_w);
    s.realized_rate_eve = 0.0;
    for (const Vec3& eve : scenario_.eves) s.realized_rate_eve = std::max(s.realized_rate_eve, rate_at(eve, s.relay_power_w));
    s.position = to_point(v.position_m);
    s.reference_position = to_point(reference_.position(t_s_));
    s.velocity_mps.x = v.velocity_mps.x();
    s.velocity_mps.y = v.velocity_mps.y();
    s.velocity_mps.z = v.velocity_mps.z();
    s.wind_mps.x = v.wind_mps.x();
    s.wind_mps.y = v.wind_mps.y();
    s.tracking_error_m = v.tracking_error_m;
    max_error_m_ = std::max(max_error_m_, v.tracking_error_m);
    s.max_tracking_error_m = max_error_m_;
    if (!samples_.empty()) {  // the reference's rate-limited yaw at t
      const double rate = scenario_.vehicle.setpoint_rate_hz;
      const long k = std::clamp(static_cast<long>(t_s_ * rate + 0.5), 0L, static_cast<long>(samples_.size()) - 1);
      s.heading_rad = samples_[k].yaw_rad;
    }
    const RealizedInformation r = links_->result();
    const Totals mission = totals();
    s.realized_secrecy_bits_per_hz = mission.realized_secrecy;
    s.bob_shortfall_bits_per_hz = mission.shortfall;
    s.planned_secrecy_bits_per_hz = mission.planned_secrecy;
    s.realized_ratio = mission.planned_secrecy != 0.0 ? mission.realized_secrecy / mission.planned_secrecy : 1.0;
    s.plan_realized_received = r.received_total;
    s.plan_realized_delivered = r.delivered_total;
    s.plan_realized_eve_information.clear();
    for (const std::vector<double>& learnt : r.learnt_eve) {
      double sum = 0.0;
      for (double x : learnt) sum += x;
      s.plan_realized_eve_information.push_back(sum);
    }
  }

  // Since the mission start [bits/Hz]: the segments before the running plan (base_) and its own.
  struct Totals {
    double realized_secrecy = 0.0, planned_secrecy = 0.0, shortfall = 0.0;
  };
  Totals totals() const {
    const RealizedInformation r = links_->result();
    Totals t = base_;
    t.realized_secrecy += r.secrecy_bits_per_hz;
    t.shortfall += r.shortfall_total * scenario_.slot_s;
    // The plan's secrecy over the same windows, each counted for the share of it flown.
    const std::size_t rated = std::min(plan_->rate_bob.size(), plan_->rate_eve.size());
    for (std::size_t k = 0; k < rated; ++k) {
      const double share = std::clamp((t_s_ - reference_.slot_window_start_s(static_cast<int>(k))) / scenario_.slot_s, 0.0, 1.0);
      t.planned_secrecy += share * (plan_->rate_bob[k] - plan_->rate_eve[k]) * scenario_.slot_s;
    }
    return t;
  }

  const TrackingParams tracking_;
  const WindParams wind_;
  RelayPlan::ConstPtr plan_;
  Scenario scenario_;
  Plan plan_core_;
  FlightReference reference_;
  std::vector<ReferenceSample> samples_;
  std::unique_ptr<VehicleSim> sim_;
  std::unique_ptr<RealizedLinks> links_;
  std::vector<std::pair<double, Vec3>> track_;  // (mission time, actual position) since the mission start
  double t_s_ = 0.0;
  double max_error_m_ = 0.0;
  double energy_j_ = 0.0;  // propulsion energy since the mission start [J]
  Totals base_;            // the mission's totals before the running plan (segments)
};

}  // namespace ros_bridge
}  // namespace uav_relay_planner
