#include "uav_relay_planner/io/plan_csv.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "uav_relay_planner/io/bounded_read.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace {

// The whole cell as a finite number, or false.
bool to_number(const std::string& cell, double& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtod(cell.c_str(), &end);
  return !cell.empty() && *end == '\0' && errno != ERANGE && std::isfinite(value);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A resumed plan must have been made with the scenario's slot_s: row n's t_s is (n - 0.5) * slot_s.
void check_slot_time(const std::vector<std::string>& cells, int t_column, size_t n, double slot_s,
                     const std::string& where) {
  const std::string cell = static_cast<size_t>(t_column) < cells.size() ? cells[t_column] : "";
  double t = 0.0;
  if (!to_number(cell, t)) throw InputError(where + ", t_s: must be a finite number (got '" + cell + "')");
  const double expected = (static_cast<double>(n) - 0.5) * slot_s;
  if (std::abs(t - expected) > 1e-9 * std::max(1.0, expected))
    throw InputError(where + ", t_s: " + cell + " is not slot " + std::to_string(n) + "'s midpoint " +
                     format_number(expected) + " for slot_s " + format_number(slot_s) +
                     " (the plan was made with another slot_s)");
}

}  // namespace

Plan parse_plan_csv(const std::string& text, const std::string& name, double slot_s) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(name + ": empty file (expected a header line)");
  const std::vector<std::string> header = split(line);
  const char* wanted[] = {"x_m", "y_m", "source_power_w", "relay_power_w"};
  // A column named twice is ambiguous (which one is the plan?): refused, never guessed.
  for (size_t i = 0; i < header.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (header[i] == header[j] && !header[i].empty())
        throw InputError(name + ": header names the column " + header[i] + " twice (columns " + std::to_string(j + 1) +
                         " and " + std::to_string(i + 1) + "); each column may appear once");
  int column[4];
  for (int c = 0; c < 4; ++c) {
    column[c] = -1;
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == wanted[c]) column[c] = static_cast<int>(i);
    if (column[c] < 0) throw InputError(name + ": header lacks the column " + wanted[c]);
  }
  int t_column = -1;
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == "t_s" && slot_s > 0.0) t_column = static_cast<int>(i);
  Plan plan;
  std::vector<double>* target[] = {&plan.x_m, &plan.y_m, &plan.source_power_w, &plan.relay_power_w};
  size_t blank_lines = 0;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      // A few blank lines (a trailing newline, an editor's) are skipped; a flood is refused.
      if (++blank_lines > kMaxPlanCsvBlankLines)
        throw InputError(name + " line " + std::to_string(line_no) + ": more than " +
                         std::to_string(kMaxPlanCsvBlankLines) + " blank lines; a plan.csv holds one row per slot");
      continue;
    }
    const std::vector<std::string> cells = split(line);
    if (plan.x_m.size() >= static_cast<size_t>(kMaxSlots))
      throw InputError(name + ": more than " + std::to_string(kMaxSlots) + " slots");
    for (int c = 0; c < 4; ++c) {
      const std::string where = name + " line " + std::to_string(line_no) + ", " + wanted[c];
      if (static_cast<size_t>(column[c]) >= cells.size()) throw InputError(where + ": missing value");
      const std::string& cell = cells[column[c]];
      double v = 0.0;
      if (!to_number(cell, v)) throw InputError(where + ": must be a finite number (got '" + cell + "')");
      target[c]->push_back(v);
    }
    if (t_column >= 0) check_slot_time(cells, t_column, plan.x_m.size(), slot_s, name + " line " + std::to_string(line_no));
  }
  if (plan.x_m.empty()) throw InputError(name + ": no slot rows after the header");
  return plan;
}

Plan read_plan_csv_file(const std::string& path, double slot_s) {
  return parse_plan_csv(read_regular_file(path, "plan.csv"), path, slot_s);
}

}  // namespace uav_relay_planner
