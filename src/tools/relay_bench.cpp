// Wall time and Ipopt iterations of a full plan on the paper scenario for growing N.
//   relay_bench [--mode ao] [--sizes 100,200,400,800,1600,3200] [--free]
// Prints a Markdown table; N is varied through slot_s = T / N (T = 100 s).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "uav_relay_planner/planner.h"

using namespace uav_relay_planner;

namespace {

std::vector<int> parse_sizes(const std::string& list) {
  std::vector<int> sizes;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) sizes.push_back(std::atoi(item.c_str()));
  return sizes;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode_name = "ao", sizes_list = "100,200,400,800,1600,3200";
  bool free_ends = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mode" && i + 1 < argc) mode_name = argv[++i];
    else if (arg == "--sizes" && i + 1 < argc) sizes_list = argv[++i];
    else if (arg == "--free") free_ends = true;
    else {
      std::fprintf(stderr, "usage: relay_bench [--mode ao|trajectory|power|static|ferry] [--sizes N,N,...] [--free]\n");
      return 2;
    }
  }
  try {
    const PlanMode mode = parse_plan_mode(mode_name);
    std::printf("| N | slot_s | mode | wall time [s] | outer it. | Ipopt it. | avg secrecy [bps/Hz] | status |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int slots : parse_sizes(sizes_list)) {
      Scenario scenario;
      scenario.slot_s = scenario.horizon_s / slots;
      if (free_ends) { scenario.start.reset(); scenario.end.reset(); }
      const auto t0 = std::chrono::steady_clock::now();
      const SolveResult r = plan_relay(scenario, PlannerOptions{}, mode);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("| %d | %g | %s | %.3f | %d | %d | %.5f | %s%s |\n", slots, scenario.slot_s, mode_name.c_str(), wall,
                  r.iterations, r.ipopt_iterations, r.evaluation.avg_secrecy_rate_bps_hz, to_string(r.status).c_str(),
                  r.success() ? "" : " (not feasible)");
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relay_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
