// Metamorphic campaign over seeded random scenarios (metamorphic.h): for each relation, how many
// scenarios checked it and how many broke it.
//   relay_campaign N [--mode best] [--seed S] [--max-slots M] [--no-sweeps]
// With the sweeps (the default) each scenario is also planned at ref_snr_db 80..200 dB and at both
// budgets -20..60 dBm (steps of 10; issue 20): 22 more plans per scenario.
// Prints one line per broken scenario on stderr and a Markdown table on stdout. Exit status 0
// when no relation broke, 1 otherwise, 2 on bad arguments.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "uav_relay_planner/campaign/metamorphic.h"

using namespace uav_relay_planner;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: relay_campaign N [--mode best|ao|...] [--seed S] [--max-slots M] [--no-sweeps]\n");
    return 2;
  }
  const int count = std::atoi(argv[1]);
  std::string mode_name = "best";
  unsigned first_seed = 1;
  RandomScenarioOptions random;
  bool sweeps = true;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mode" && i + 1 < argc) mode_name = argv[++i];
    else if (arg == "--seed" && i + 1 < argc) first_seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (arg == "--max-slots" && i + 1 < argc) random.max_slots = std::atoi(argv[++i]);
    else if (arg == "--no-sweeps") sweeps = false;
    else {
      std::fprintf(stderr, "relay_campaign: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  if (count < 1 || random.max_slots < random.min_slots) {
    std::fprintf(stderr, "relay_campaign: N must be >= 1 and --max-slots >= %d\n", random.min_slots);
    return 2;
  }
  try {
    const PlanMode mode = parse_plan_mode(mode_name);
    std::vector<std::string> order;
    std::map<std::string, std::pair<int, int>> tally;  // name -> (checked, broken)
    int broken_scenarios = 0;
    const auto began = std::chrono::steady_clock::now();
    for (int i = 0; i < count; ++i) {
      const unsigned seed = first_seed + static_cast<unsigned>(i);
      const Scenario scenario = random_scenario(seed, random);
      RelationReport report = check_relations(scenario, PlannerOptions{}, mode);
      if (sweeps)
        for (Relation& r : check_sweep_relations(scenario, PlannerOptions{}, mode)) report.relations.push_back(std::move(r));
      for (const Relation& r : report.relations) {
        if (!tally.count(r.name)) order.push_back(r.name);
        ++tally[r.name].first;
        if (!r.holds) ++tally[r.name].second;
      }
      const std::string failures = report.failures();
      if (!failures.empty()) {
        ++broken_scenarios;
        std::fprintf(stderr, "seed %u: %s\n", seed, failures.c_str());
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    std::printf("campaign: %d scenarios (seeds %u..%u), mode %s, %.0f s; %d with a broken relation\n\n", count,
                first_seed, first_seed + count - 1, mode_name.c_str(), wall, broken_scenarios);
    std::printf("| relation | checked | violated |\n|---|---|---|\n");
    for (const std::string& name : order)
      std::printf("| %s | %d | %d |\n", name.c_str(), tally[name].first, tally[name].second);
    return broken_scenarios == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relay_campaign: error: %s\n", e.what());
    return 2;
  }
}
