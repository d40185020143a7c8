// From a plan to a flight: the time-parameterised reference a vehicle tracks. ROS-free.
//
// The curve is the uniform quadratic B-spline whose control points are the evaluator's flown path
// (flown_path(): the fixed start, every slot, the fixed end) with one point added before it and one
// after. Why this curve:
//  - it is C1 (position and velocity continuous), so a flight stack gets a velocity it can follow;
//  - its velocity at any time is a convex combination of two consecutive moves / slot_s, so the
//    speed never exceeds the plan's (max_speed_mps);
//  - its acceleration is piecewise constant and equal to the plan's second differences / slot_s^2,
//    so the plan's acceleration limit (families/accel.cpp) carries over exactly;
//  - it passes within |second difference| / 8 = a slot_s^2 / 8 of every planned point, at the
//    middle of that point's slot, so the secrecy along it stays close to the plan's.
// The added points: before a fixed start, start - v0 slot_s with v0 the start velocity (at rest by
// default, so the reference leaves the start at rest, on the accel family's first row); after a
// fixed end the end itself when vehicle.end_at_rest (it arrives at rest). A free start or end, or
// end_at_rest: false, is flown through at the plan's first / last velocity.
//
// A start height other than altitude_m (vehicle.start_altitude_m): the reference first climbs (or
// descends) vertically above the first knot, at rest horizontally, with a trapezoidal speed
// profile (max_climb_rate_mps, accelerating at max_accel_mps2 or kDefaultClimbAccel_mps2), and
// every time below is then later by climb_s().
//
// The flight clock: t = 0 when the reference leaves its first knot (at the start, at rest, for a
// fresh mission); waypoint k of the flown path is passed nearest at (k + 1/2) slot_s, and slot n's
// schedule applies in its window [(n + s) slot_s, (n + s + 1) slot_s), s = 1 with a fixed start,
// 0 without (the curve is nearest slot n's point in the middle of that window). The reference
// ends at (waypoints) * slot_s, at the end.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// Vertical acceleration of a climb without an acceleration limit [m/s^2].
constexpr double kDefaultClimbAccel_mps2 = 2.0;

// One sample of the reference on the flight clock.
struct ReferenceSample {
  double t_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 accel_mps2 = Vec3::Zero();
  double yaw_rad = 0.0;         // ENU heading, in (-pi, pi]
  double yaw_rate_radps = 0.0;  // the rate-limited yaw's rate towards the next sample
};

// The position curve: evaluable at any time, independent of yaw and sampling.
class FlightReference {
 public:
  FlightReference() = default;
  FlightReference(const Scenario& scenario, const Plan& plan);

  double duration_s() const { return climb_s_ + segments() * slot_s_; }
  double slot_s() const { return slot_s_; }
  // Mission time where slot n's schedule window begins.
  double slot_window_start_s(int n) const { return climb_s_ + (n + slot_offset_) * slot_s_; }
  // The climb (or descent) from vehicle.start_altitude_m before the horizontal flight [s]; 0 without.
  double climb_s() const { return climb_s_; }
  int slots() const { return slots_; }
  // Clamped to [0, duration_s()]: before it the vehicle holds at the first knot, after it at the last.
  Vec3 position(double t_s) const;
  Vec3 velocity(double t_s) const;  // 0 outside [0, duration_s()] when the ends are at rest
  Vec3 accel(double t_s) const;
  // Worst speed / acceleration over the whole curve, exact (not sampled) [m/s], [m/s^2].
  double worst_speed_mps() const;
  double worst_accel_mps2() const;
  const std::vector<Vec2>& control_points() const { return control_; }

 private:
  int segments() const { return static_cast<int>(control_.size()) - 2; }
  // The segment holding t and the local parameter u in [0, 1].
  int locate(double t_s, double* u) const;

  // The vertical profile of the climb at time t (clamped to [0, climb_s_]).
  struct Vertical {
    double z_m, vz_mps, az_mps2;
  };
  Vertical climb_at(double t_s) const;
  bool climbing(double t_s) const { return climb_s_ > 0.0 && t_s < climb_s_; }

  std::vector<Vec2> control_;
  double slot_s_ = 1.0;
  double altitude_m_ = 0.0;
  double climb_from_m_ = 0.0;    // the start's height
  double climb_speed_mps_ = 0.0;  // cruise vertical speed (max_climb_rate_mps, or less on a short climb)
  double climb_accel_mps2_ = 0.0;
  double climb_s_ = 0.0;
  int slot_offset_ = 0;  // 1 with a fixed start
  int slots_ = 0;
};

// The reference sampled at vehicle.setpoint_rate_hz from t = 0 to its end (the end included),
// with yaw by vehicle.yaw_policy, rate-limited to vehicle.max_yaw_rate_radps.
std::vector<ReferenceSample> sample_reference(const Scenario& scenario, const FlightReference& reference);

// The secrecy the plan's powers give along the reference: per slot, each link's rate averaged
// over the slot's window (Gauss-Legendre on the curve), then sum_n (R_b - max_k R_e,k) as the
// evaluator sums it (nominal eve positions).
struct ReferenceSecrecy {
  double secrecy_rate_bits_per_hz = 0.0;  // the evaluator's unit: a sum over slots
  double avg_secrecy_rate_bps_hz = 0.0;   // the same / N
  std::vector<double> rate_relay, rate_bob, rate_eve;  // per slot, window-averaged
};
ReferenceSecrecy reference_secrecy(const Scenario& scenario, const Plan& plan, const FlightReference& reference);

// What summary.json reports of a plan's reference.
struct ReferenceReport {
  double duration_s = 0.0;
  double worst_speed_mps = 0.0;
  double worst_accel_mps2 = 0.0;
  double worst_yaw_rate_radps = 0.0;  // of the samples
  double start_speed_mps = 0.0;       // the reference's speed at t = 0
  double max_deviation_m = 0.0;       // from a planned point, at the middle of its window
  double avg_secrecy_rate_bps_hz = 0.0;
  double secrecy_ratio = 0.0;         // reference / plan secrecy (1 when the plan's is 0)
  int samples = 0;
};
ReferenceReport report_reference(const Scenario& scenario, const Plan& plan, const FlightReference& reference,
                                 const std::vector<ReferenceSample>& samples, double plan_avg_secrecy_bps_hz);

// reference.csv: a header line
//   t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_rad_s
// then one row per sample, %.17g.
std::string format_reference_csv(const std::vector<ReferenceSample>& samples);

// Shortest signed angle from a to b, in (-pi, pi].
double angle_difference(double a, double b);

}  // namespace uav_relay_planner
