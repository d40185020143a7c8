// Files of the source tree, for tests that hold documentation to the code (README tables).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace uav_relay_planner_test {

#ifdef UAV_RELAY_PLANNER_SOURCE_DIR
// The text of a file of the source tree ("" when it is missing).
inline std::string read_source(const std::string& rel) {
  std::ifstream in(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/" + rel);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
#endif

}  // namespace uav_relay_planner_test
