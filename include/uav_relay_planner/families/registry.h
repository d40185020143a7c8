// The one list of constraint families. Adding a family: a class in families/ (one file) and a
// line in registry.cpp; the evaluator, summary.json, the ROS plan message, the subproblems' rows
// and the YAML keys follow from the list.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/families/family.h"

namespace uav_relay_planner {

// In report order (Violations, summary.json): the order of the list in registry.cpp.
const std::vector<const ConstraintFamily*>& families();
// Index of the family in families(); -1 if unknown.
int family_index(const std::string& name);

// Every family's rows for the subproblem, position families first, then power families.
void add_family_rows(const RowContext& context);

}  // namespace uav_relay_planner
