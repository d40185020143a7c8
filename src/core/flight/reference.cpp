// The flight reference: a quadratic B-spline on the flown path (flight/reference.h).
#include "uav_relay_planner/flight/reference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/channel.h"

namespace uav_relay_planner {
namespace {

// Gauss-Legendre nodes and weights on [0, 1]: the window averages are exact for polynomials of
// degree 9, far finer than a rate varies over one slot.
constexpr std::array<double, 5> kNodes = {0.046910077030668, 0.230765344947158, 0.5, 0.769234655052842,
                                          0.953089922969332};
constexpr std::array<double, 5> kWeights = {0.118463442528095, 0.239314335249683, 0.284444444444444,
                                            0.239314335249683, 0.118463442528095};

Vec3 lift(const Vec2& v, double z) { return Vec3(v.x(), v.y(), z); }

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

double angle_difference(double a, double b) { return wrap_angle(b - a); }

FlightReference::FlightReference(const Scenario& s, const Plan& plan)
    : slot_s_(s.slot_s), altitude_m_(s.altitude_m), slot_offset_(s.start ? 1 : 0), slots_(plan.slots()) {
  const std::vector<Vec2> path = flown_path(s, plan);
  // Before the path: the start left at its velocity (a free start: flown through at the first move).
  Vec2 before = path.size() >= 2 ? Vec2(2.0 * path[0] - path[1]) : path.front();
  if (s.start) before = *s.start - s.start_velocity_mps() * s.slot_s;
  // After it: the end held (at rest), or flown through at the last move.
  Vec2 after = path.size() >= 2 ? Vec2(2.0 * path.back() - path[path.size() - 2]) : path.back();
  if (s.end && s.vehicle.end_at_rest) after = *s.end;
  control_.reserve(path.size() + 2);
  control_.push_back(before);
  control_.insert(control_.end(), path.begin(), path.end());
  control_.push_back(after);
  if (s.vehicle.start_altitude_m && *s.vehicle.start_altitude_m != s.altitude_m) {
    climb_from_m_ = *s.vehicle.start_altitude_m;
    const double height = std::abs(s.altitude_m - climb_from_m_);
    climb_accel_mps2_ = s.max_accel_mps2.value_or(kDefaultClimbAccel_mps2);
    climb_speed_mps_ = std::min(s.vehicle.max_climb_rate_mps, std::sqrt(height * climb_accel_mps2_));  // triangle if short
    climb_s_ = height / climb_speed_mps_ + climb_speed_mps_ / climb_accel_mps2_;
  }
}

FlightReference::Vertical FlightReference::climb_at(double t_s) const {
  const double a = climb_accel_mps2_, v = climb_speed_mps_, ramp = v / a;
  const double sign = altitude_m_ >= climb_from_m_ ? 1.0 : -1.0;
  const double t = std::clamp(t_s, 0.0, climb_s_);
  double h = 0.0, speed = 0.0, accel = 0.0;
  if (t < ramp) {
    h = 0.5 * a * t * t, speed = a * t, accel = a;
  } else if (t <= climb_s_ - ramp) {
    h = 0.5 * v * ramp + v * (t - ramp), speed = v;
  } else {
    const double left = climb_s_ - t;
    h = std::abs(altitude_m_ - climb_from_m_) - 0.5 * a * left * left, speed = a * left, accel = -a;
  }
  return Vertical{climb_from_m_ + sign * h, sign * speed, t_s < 0.0 || t_s > climb_s_ ? 0.0 : sign * accel};
}

int FlightReference::locate(double t_s, double* u) const {
  const int last = segments() - 1;
  const double x = std::clamp(t_s / slot_s_, 0.0, static_cast<double>(segments()));
  const int j = std::min(static_cast<int>(std::floor(x)), last);
  *u = x - j;
  return j;
}

Vec3 FlightReference::position(double t_s) const {
  if (control_.size() < 3) return Vec3::Zero();
  if (climbing(t_s)) return lift(0.5 * (control_[0] + control_[1]), climb_at(t_s).z_m);  // above the first knot
  t_s -= climb_s_;
  double u = 0.0;
  const int j = locate(t_s, &u);
  const Vec2 p = 0.5 * (1.0 - u) * (1.0 - u) * control_[j] + (0.5 + u - u * u) * control_[j + 1] +
                 0.5 * u * u * control_[j + 2];
  return lift(p, altitude_m_);
}

Vec3 FlightReference::velocity(double t_s) const {
  if (control_.size() < 3) return Vec3::Zero();
  if (climbing(t_s)) return Vec3(0.0, 0.0, climb_at(t_s).vz_mps);
  t_s -= climb_s_;
  double u = 0.0;
  const int j = locate(t_s, &u);
  if (t_s < 0.0) u = 0.0;  // held before the start: the first knot's velocity
  const Vec2 v = ((u - 1.0) * control_[j] + (1.0 - 2.0 * u) * control_[j + 1] + u * control_[j + 2]) / slot_s_;
  return lift(v, 0.0);
}

Vec3 FlightReference::accel(double t_s) const {
  if (control_.size() < 3 || t_s < 0.0 || t_s > duration_s()) return Vec3::Zero();
  if (climbing(t_s)) return Vec3(0.0, 0.0, climb_at(t_s).az_mps2);
  t_s -= climb_s_;
  double u = 0.0;
  const int j = locate(t_s, &u);
  return lift((control_[j] - 2.0 * control_[j + 1] + control_[j + 2]) / (slot_s_ * slot_s_), 0.0);
}

double FlightReference::worst_speed_mps() const {
  // The velocity is linear on each segment: its norm peaks at a knot.
  double worst = climb_speed_mps_;
  for (size_t i = 0; i + 1 < control_.size(); ++i) worst = std::max(worst, (control_[i + 1] - control_[i]).norm() / slot_s_);
  return worst;
}

double FlightReference::worst_accel_mps2() const {
  double worst = climb_s_ > 0.0 ? climb_accel_mps2_ : 0.0;
  for (size_t i = 1; i + 1 < control_.size(); ++i)
    worst = std::max(worst, (control_[i + 1] - 2.0 * control_[i] + control_[i - 1]).norm() / (slot_s_ * slot_s_));
  return worst;
}

std::vector<ReferenceSample> sample_reference(const Scenario& s, const FlightReference& r) {
  const double period = 1.0 / s.vehicle.setpoint_rate_hz;
  const double duration = r.duration_s();
  const long count = static_cast<long>(std::floor(duration / period + 1e-9)) + 1;
  std::vector<ReferenceSample> out;
  out.reserve(count + 1);
  for (long k = 0; k < count; ++k) {
    ReferenceSample x;
    x.t_s = k * period;
    out.push_back(x);
  }
  if (duration - out.back().t_s > 1e-9) {  // the end itself
    ReferenceSample x;
    x.t_s = duration;
    out.push_back(x);
  }
  for (ReferenceSample& x : out) {
    x.position_m = r.position(x.t_s);
    x.velocity_mps = r.velocity(x.t_s);
    x.accel_mps2 = r.accel(x.t_s);
  }
  // The heading each policy wants; the motion policy holds its last heading when slow, and starts
  // with the first heading it will fly (a vehicle at rest is turned before it leaves).
  const Vec2 bob(s.bob.x(), s.bob.y());
  std::vector<double> wanted(out.size(), s.vehicle.fixed_yaw_rad);
  if (s.vehicle.yaw_policy == YawPolicy::kFaceBob) {
    for (size_t k = 0; k < out.size(); ++k) {
      const Vec2 to_bob = bob - out[k].position_m.head<2>();
      wanted[k] = to_bob.norm() > 1e-9 ? std::atan2(to_bob.y(), to_bob.x()) : (k > 0 ? wanted[k - 1] : 0.0);
    }
  } else if (s.vehicle.yaw_policy == YawPolicy::kMotion) {
    double held = s.vehicle.fixed_yaw_rad;
    for (const ReferenceSample& x : out) {
      if (x.velocity_mps.head<2>().norm() >= s.vehicle.yaw_hold_speed_mps && x.velocity_mps.head<2>().norm() > 0.0) {
        held = std::atan2(x.velocity_mps.y(), x.velocity_mps.x());
        break;
      }
    }
    for (size_t k = 0; k < out.size(); ++k) {
      const Vec3& v = out[k].velocity_mps;
      if (v.head<2>().norm() >= s.vehicle.yaw_hold_speed_mps && v.head<2>().norm() > 0.0) held = std::atan2(v.y(), v.x());
      wanted[k] = held;
    }
  }
  // Rate-limited tracking of the wanted heading; the rate is the step to the next sample.
  double yaw = wrap_angle(wanted.front());
  for (size_t k = 0; k < out.size(); ++k) {
    if (k > 0) {
      const double dt = out[k].t_s - out[k - 1].t_s;
      const double step = std::clamp(angle_difference(yaw, wanted[k]), -s.vehicle.max_yaw_rate_radps * dt,
                                     s.vehicle.max_yaw_rate_radps * dt);
      out[k - 1].yaw_rate_radps = dt > 0.0 ? step / dt : 0.0;
      yaw = wrap_angle(yaw + step);
    }
    out[k].yaw_rad = yaw;
  }
  return out;
}

ReferenceSecrecy reference_secrecy(const Scenario& s, const Plan& plan, const FlightReference& r) {
  const int slots = plan.slots();
  const double g0 = s.ref_snr();
  const GroundLink alice(s.alice, s.altitude_m), bob(s.bob, s.altitude_m);
  std::vector<GroundLink> eves;
  for (const Vec3& e : s.eves) eves.emplace_back(e, s.altitude_m);
  ReferenceSecrecy out;
  out.rate_relay.assign(slots, 0.0);
  out.rate_bob.assign(slots, 0.0);
  out.rate_eve.assign(slots, 0.0);
  for (int n = 0; n < slots; ++n) {
    std::vector<double> eve(eves.size(), 0.0);
    for (size_t i = 0; i < kNodes.size(); ++i) {
      const Vec2 q = r.position(r.slot_window_start_s(n) + kNodes[i] * s.slot_s).head<2>();
      out.rate_relay[n] += kWeights[i] * link_rate(plan.source_power_w[n], g0, alice.distance_sq_m2(q));
      out.rate_bob[n] += kWeights[i] * link_rate(plan.relay_power_w[n], g0, bob.distance_sq_m2(q));
      for (size_t k = 0; k < eves.size(); ++k) eve[k] += kWeights[i] * link_rate(plan.relay_power_w[n], g0, eves[k].distance_sq_m2(q));
    }
    out.rate_eve[n] = *std::max_element(eve.begin(), eve.end());
    out.secrecy_rate_bits_per_hz += out.rate_bob[n] - out.rate_eve[n];
  }
  out.avg_secrecy_rate_bps_hz = slots > 0 ? out.secrecy_rate_bits_per_hz / slots : 0.0;
  return out;
}

ReferenceReport report_reference(const Scenario& s, const Plan& plan, const FlightReference& r,
                                 const std::vector<ReferenceSample>& samples, double plan_avg_secrecy_bps_hz) {
  ReferenceReport out;
  out.duration_s = r.duration_s();
  out.worst_speed_mps = r.worst_speed_mps();
  out.worst_accel_mps2 = r.worst_accel_mps2();
  for (const ReferenceSample& x : samples) out.worst_yaw_rate_radps = std::max(out.worst_yaw_rate_radps, std::abs(x.yaw_rate_radps));
  out.start_speed_mps = r.velocity(0.0).norm();
  for (int n = 0; n < plan.slots(); ++n)
    out.max_deviation_m = std::max(
        out.max_deviation_m, (r.position(r.slot_window_start_s(n) + 0.5 * s.slot_s).head<2>() - plan.position(n)).norm());
  out.avg_secrecy_rate_bps_hz = reference_secrecy(s, plan, r).avg_secrecy_rate_bps_hz;
  out.secrecy_ratio = plan_avg_secrecy_bps_hz != 0.0 ? out.avg_secrecy_rate_bps_hz / plan_avg_secrecy_bps_hz : 1.0;
  out.samples = static_cast<int>(samples.size());
  return out;
}

std::string format_reference_csv(const std::vector<ReferenceSample>& samples) {
  std::string out = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_rad_s\n";
  char line[512];
  for (const ReferenceSample& x : samples) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x.t_s,
                  x.position_m.x(), x.position_m.y(), x.position_m.z(), x.velocity_mps.x(), x.velocity_mps.y(),
                  x.velocity_mps.z(), x.accel_mps2.x(), x.accel_mps2.y(), x.accel_mps2.z(), x.yaw_rad, x.yaw_rate_radps);
    out += line;
  }
  return out;
}

}  // namespace uav_relay_planner
