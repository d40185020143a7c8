// What the vehicle can fly, beyond the planner's speed and acceleration limits (max_speed_mps,
// max_accel_mps2 on Scenario): how it starts and stops, how fast it turns and climbs, and how the
// flight reference is sampled (flight/reference.h). ROS-free.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "uav_relay_planner/model/propulsion.h"

namespace uav_relay_planner {

enum class YawPolicy {
  kMotion,   // heading of the velocity, held while the speed is below yaw_hold_speed_mps
  kFixed,    // fixed_yaw_rad throughout
  kFaceBob,  // towards Bob's horizontal position
};

const char* yaw_policy_name(YawPolicy policy);
// Throws InputError naming `field` for a name other than motion, fixed, face_bob.
YawPolicy parse_yaw_policy(const std::string& name, const std::string& field);

struct VehicleProfile {
  // Velocity at a fixed start [m/s] (default: at rest). The acceleration limit, when set, holds
  // on the first move from it. A mission under way (initial_state) carries its own velocity.
  Eigen::Vector2d start_velocity_mps = Eigen::Vector2d::Zero();
  bool end_at_rest = true;              // the acceleration limit brings the UAV to rest at a fixed end
  double max_yaw_rate_radps = 1.0;      // yaw-rate limit of the reference [rad/s]
  double max_climb_rate_mps = 3.0;      // vertical speed of a climb to altitude_m [m/s]
  YawPolicy yaw_policy = YawPolicy::kMotion;
  double yaw_hold_speed_mps = 0.5;      // below it, the motion policy holds its last heading [m/s]
  double fixed_yaw_rad = 0.0;           // the fixed policy's heading [rad], ENU (0 = +x)
  double setpoint_rate_hz = 50.0;       // reference / setpoint sample rate [Hz]
  // Height of the UAV at the start when it is not altitude_m (e.g. on the ground, or a planner
  // node's ENDPOINT_CURRENT from the UAV's tf): the reference climbs (or descends) there at
  // max_climb_rate_mps, at rest horizontally, before the mission's first slot. Empty = at altitude.
  std::optional<double> start_altitude_m;
  // Propulsion power model (propulsion.h): `vehicle.propulsion` picks the kind, `vehicle.rotary_wing`
  // and `vehicle.fixed_wing` set its parameters. A fixed wing's min_speed_mps bounds every move
  // (families/min_speed.cpp); otherwise reported (a plan's energy) unless budgeted or priced.
  PropulsionModel propulsion;

  bool operator==(const VehicleProfile& o) const {
    return start_velocity_mps == o.start_velocity_mps && end_at_rest == o.end_at_rest &&
           max_yaw_rate_radps == o.max_yaw_rate_radps && max_climb_rate_mps == o.max_climb_rate_mps &&
           yaw_policy == o.yaw_policy && yaw_hold_speed_mps == o.yaw_hold_speed_mps &&
           fixed_yaw_rad == o.fixed_yaw_rad && setpoint_rate_hz == o.setpoint_rate_hz &&
           start_altitude_m == o.start_altitude_m && propulsion == o.propulsion;
  }
};

// Throws InputError naming the first broken rule ("vehicle.max_yaw_rate_radps: ...").
void validate(const VehicleProfile& vehicle);

}  // namespace uav_relay_planner
