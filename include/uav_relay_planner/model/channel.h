// Free-space air-to-ground channel: gain g0/d^2, rates in bits/s/Hz.
#pragma once

#include <cmath>

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// The UAV at horizontal point q and altitude H sees ground node p at squared distance
// |q - p.xy|^2 + (H - p.z)^2. `vertical_sq_m2` is the second part, fixed for the mission.
struct GroundLink {
  Vec2 node_xy;
  double vertical_sq_m2;
  GroundLink(const Vec3& node, double altitude_m)
      : node_xy(node.x(), node.y()), vertical_sq_m2((altitude_m - node.z()) * (altitude_m - node.z())) {}
  double horizontal_sq_m2(const Vec2& q) const { return (q - node_xy).squaredNorm(); }
  double distance_sq_m2(const Vec2& q) const { return horizontal_sq_m2(q) + vertical_sq_m2; }
};

// log2(1 + snr), through log1p: 1 + snr rounds a tiny snr (< 1.1e-16) to a rate of 0.
inline double rate_bps_hz(double snr) { return std::log1p(snr) / M_LN2; }

// Rate of a link with transmit power p [W], reference SNR g0 and squared distance d2 [m^2].
inline double link_rate(double power_w, double ref_snr, double distance_sq_m2) {
  return rate_bps_hz(power_w * ref_snr / distance_sq_m2);
}

}  // namespace uav_relay_planner
