// Reading a plan back from the plan.csv that write_outputs() wrote (output_io.h), to re-evaluate it.
#pragma once

#include <string>

#include "uav_relay_planner/model/plan.h"

namespace uav_relay_planner {

// Needs the columns x_m, y_m, source_power_w and relay_power_w (any order, others ignored) and one
// row per slot. Throws InputError naming the file, the line and the column on any malformed entry.
Plan read_plan_csv_file(const std::string& path);
Plan parse_plan_csv(const std::string& text, const std::string& name = "plan.csv");

}  // namespace uav_relay_planner
