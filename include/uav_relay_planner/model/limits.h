// The bounded input range (README "Limits and failure behaviour"). Inside it every derived
// quantity (distances, squared distances, SNRs, slot and grid counts) is a finite double well
// away from overflow, so no count computed from it can be NaN or exceed an int.
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace uav_relay_planner {

// Every coordinate (ground nodes, start/end, zone centres and vertices, flight-area bounds) and
// the altitude: |value| <= this [m] (1000 km).
constexpr double kMaxCoordinate_m = 1e6;
// Lengths (radius_m, clearance_m) are at most this [m].
constexpr double kMaxLength_m = 1e6;
// The UAV flies at least this far above every ground node [m]: the free-space gain g0/d^2 is
// only a model of the far field, and d^2 >= 1 keeps every SNR finite.
constexpr double kMinAltitudeClearance_m = 1.0;
// Mission length cap [s] (11.6 days) and speed cap [m/s].
constexpr double kMaxHorizon_s = 1e6;
constexpr double kMaxSpeed_mps = 1e3;

// `value` as an int count when it is a finite number in [0, max]; -1 otherwise (NaN, negative,
// too large), so callers test the result instead of casting an unchecked double (int(NaN) and
// int(1e300) are undefined behaviour).
inline int checked_count(double value, int max) {
  if (!(value >= 0.0) || !(value <= static_cast<double>(max))) return -1;
  return static_cast<int>(value);
}

}  // namespace uav_relay_planner
