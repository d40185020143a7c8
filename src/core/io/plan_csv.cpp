#include "uav_relay_planner/io/plan_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

Plan parse_plan_csv(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw InputError(name + ": empty file (expected a header line)");
  const std::vector<std::string> header = split(line);
  const char* wanted[] = {"x_m", "y_m", "source_power_w", "relay_power_w"};
  int column[4];
  for (int c = 0; c < 4; ++c) {
    column[c] = -1;
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == wanted[c]) column[c] = static_cast<int>(i);
    if (column[c] < 0) throw InputError(name + ": header lacks the column " + wanted[c]);
  }
  Plan plan;
  std::vector<double>* target[] = {&plan.x_m, &plan.y_m, &plan.source_power_w, &plan.relay_power_w};
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (plan.x_m.size() >= static_cast<size_t>(kMaxSlots))
      throw InputError(name + ": more than " + std::to_string(kMaxSlots) + " slots");
    for (int c = 0; c < 4; ++c) {
      const std::string where = name + " line " + std::to_string(line_no) + ", " + wanted[c];
      if (static_cast<size_t>(column[c]) >= cells.size()) throw InputError(where + ": missing value");
      const std::string& cell = cells[column[c]];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw InputError(where + ": must be a finite number (got '" + cell + "')");
      target[c]->push_back(v);
    }
  }
  if (plan.x_m.empty()) throw InputError(name + ": no slot rows after the header");
  return plan;
}

Plan read_plan_csv_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plan_csv(text.str(), path);
}

}  // namespace uav_relay_planner
