// Vehicle profile names and validation (vehicle_profile.h).
#include "uav_relay_planner/model/vehicle_profile.h"

#include <cmath>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"

namespace uav_relay_planner {
namespace {

// Beyond these a "vehicle" is a typo: 100 rad/s of yaw, 1 km/s of climb, 10 kHz setpoints.
constexpr double kMaxYawRate_radps = 100.0;
constexpr double kMaxClimbRate_mps = 1000.0;
constexpr double kMaxSetpointRate_hz = 10000.0;
constexpr double kMaxStartSpeed_mps = 1000.0;

[[noreturn]] void fail(const std::string& field, const std::string& rule) { throw InputError("vehicle." + field, rule); }

void require_in(const std::string& field, double v, double lo, double hi, const std::string& unit, bool open_low) {
  const bool ok = std::isfinite(v) && (open_low ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    fail(field, "must be a finite number in " + std::string(open_low ? "(" : "[") + format_number(lo) + ", " +
                    format_number(hi) + "] " + unit + " (got " + format_number(v) + ")");
}

}  // namespace

const char* yaw_policy_name(YawPolicy policy) {
  switch (policy) {
    case YawPolicy::kFixed: return "fixed";
    case YawPolicy::kFaceBob: return "face_bob";
    case YawPolicy::kMotion: break;
  }
  return "motion";
}

YawPolicy parse_yaw_policy(const std::string& name, const std::string& field) {
  if (name == "motion") return YawPolicy::kMotion;
  if (name == "fixed") return YawPolicy::kFixed;
  if (name == "face_bob") return YawPolicy::kFaceBob;
  throw InputError(field, "must be motion, fixed or face_bob (got '" + name + "')");
}

void validate(const VehicleProfile& v) {
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(v.start_velocity_mps[i]))
      fail("start_velocity_mps[" + std::to_string(i) + "]", "must be a finite number [m/s]");
  if (v.start_velocity_mps.norm() > kMaxStartSpeed_mps)
    fail("start_velocity_mps", "speed must be at most " + format_number(kMaxStartSpeed_mps) + " m/s (got " +
                                   format_number(v.start_velocity_mps.norm()) + ")");
  require_in("max_yaw_rate_radps", v.max_yaw_rate_radps, 0.0, kMaxYawRate_radps, "rad/s", true);
  require_in("max_climb_rate_mps", v.max_climb_rate_mps, 0.0, kMaxClimbRate_mps, "m/s", true);
  require_in("yaw_hold_speed_mps", v.yaw_hold_speed_mps, 0.0, kMaxStartSpeed_mps, "m/s", false);
  require_in("fixed_yaw_rad", v.fixed_yaw_rad, -2.0 * M_PI, 2.0 * M_PI, "rad", false);
  require_in("setpoint_rate_hz", v.setpoint_rate_hz, 0.0, kMaxSetpointRate_hz, "Hz", true);
  if (v.start_altitude_m) require_in("start_altitude_m", *v.start_altitude_m, -1e6, 1e6, "m", false);
  validate(v.propulsion, "vehicle.");
}

}  // namespace uav_relay_planner
