// plan.csv reader (plan_csv.h).
#include "uav_relay_planner/io/plan_csv.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {
namespace {

const char* kHeader = "n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// The whole cell as a finite number, or false.
bool to_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  char* end = nullptr;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(value);
}

}  // namespace

Plan parse_plan_csv(const std::string& text, double slot_s, const std::string& field, const std::string& where) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& rule) -> Plan {
    throw InputError(field + ": " + where + " line " + std::to_string(line_no) + ": " + rule);
  };
  ++line_no;
  if (!std::getline(in, line) || line != kHeader) return fail(std::string("must be a plan.csv with header ") + kHeader);
  Plan plan;
  const char* names[] = {"n", "t_s", "x_m", "y_m", "z_m", "source_power_w", "relay_power_w"};
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != 10) fail("must have 10 comma-separated fields (got " + std::to_string(cells.size()) + ")");
    double v[7];
    for (int i = 0; i < 7; ++i)
      if (!to_number(cells[i], v[i])) fail(std::string(names[i]) + " must be a finite number (got '" + cells[i] + "')");
    const int n = plan.slots() + 1;
    if (v[0] != n) fail("n must be " + std::to_string(n) + " (slots in order from 1; got " + cells[0] + ")");
    const double t = (n - 0.5) * slot_s;
    if (std::abs(v[1] - t) > 1e-9 * std::max(1.0, t))
      fail("t_s " + cells[1] + " is not slot " + std::to_string(n) + "'s midpoint " + format_number(t) +
           " for slot_s " + format_number(slot_s) + " (the plan was made with another slot_s)");
    plan.x_m.push_back(v[2]);
    plan.y_m.push_back(v[3]);
    plan.source_power_w.push_back(v[5]);
    plan.relay_power_w.push_back(v[6]);
  }
  if (plan.slots() == 0) fail("holds no slots");
  return plan;
}

Plan read_plan_csv(const std::string& path, double slot_s, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(field + ": cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(field + ": cannot read '" + path + "'");
  return parse_plan_csv(text.str(), slot_s, field, path);
}

}  // namespace uav_relay_planner
