#include "uav_relay_planner/model/format.h"

#include <cmath>
#include <cstdio>

namespace uav_relay_planner {

std::string format_number(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, value);
  return buf;
}

}  // namespace uav_relay_planner
