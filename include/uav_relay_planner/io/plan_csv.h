// Reading a plan back from the plan.csv that write_outputs() wrote (output_io.h), to re-evaluate it
// or to resume it (relay_plan --resume).
#pragma once

#include <cstddef>
#include <string>

#include "uav_relay_planner/model/plan.h"

namespace uav_relay_planner {

// Blank lines a plan.csv may hold (skipped); more are refused.
constexpr std::size_t kMaxPlanCsvBlankLines = 1000;

// Needs the columns x_m, y_m, source_power_w and relay_power_w (any order, others ignored) and one
// row per slot. With slot_s > 0 and a t_s column, each row's t_s must be its slot's midpoint
// (n - 0.5) * slot_s: a plan made with another slot_s is refused. Throws InputError naming the file,
// the line and the column on any malformed entry, on a column named twice in the header, and
// (read_plan_csv_file) on a file that is not a regular file of at most kMaxInputFileBytes
// (io/bounded_read.h).
Plan read_plan_csv_file(const std::string& path, double slot_s = 0.0);
Plan parse_plan_csv(const std::string& text, const std::string& name = "plan.csv", double slot_s = 0.0);

}  // namespace uav_relay_planner
