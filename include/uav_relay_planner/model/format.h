// Number formatting shared by error messages and output files.
#pragma once

#include <string>

namespace uav_relay_planner {

// printf "%.<digits>g", with non-finite values as nan, inf, -inf.
std::string format_number(double value, int digits = 10);

}  // namespace uav_relay_planner
