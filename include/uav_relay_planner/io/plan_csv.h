// Reading a plan.csv (output_io.h writes it) back into a Plan: the old plan of a resumed mission.
#pragma once

#include <string>

#include "uav_relay_planner/model/plan.h"

namespace uav_relay_planner {

// Parses format_plan_csv's output: its header, then rows n = 1, 2, ... with t_s = (n - 0.5) *
// slot_s and finite positions and powers. Throws InputError "<field>: <where> line L: <rule>".
Plan parse_plan_csv(const std::string& text, double slot_s, const std::string& field, const std::string& where);
// The same from a file; a missing or unreadable file is an InputError too.
Plan read_plan_csv(const std::string& path, double slot_s, const std::string& field);

}  // namespace uav_relay_planner
