// Private helpers of the family files (not installed).
#pragma once

namespace uav_relay_planner {
namespace families_detail {

inline double positive_part(double v) { return v > 0.0 ? v : 0.0; }

}  // namespace families_detail
}  // namespace uav_relay_planner
