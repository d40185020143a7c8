// Wall time and Ipopt iterations of a full plan on the paper scenario for growing N.
//   relay_bench [--mode MODE] [--sizes 100,200,400,800,1600,3200] [--free] [--repeat K] [--concurrent C]
//               [--budget-fraction F] [--replan]
// Prints a Markdown table; N is varied through slot_s = T / N (T = 100 s). With --repeat K each
// size is planned K times and the fastest run (by wall time) is reported; "cpu" is the process
// CPU time of that run (user + system), which other load on the machine disturbs less.
// With --concurrent C each size is also planned C times at once (C threads, one process): the
// table adds the wall time of that batch, its ratio to one plan, and whether every concurrent
// result equals the single one bit for bit. With --budget-fraction F each size is planned again
// under a battery budget, max_energy_j = F x the unconstrained plan's propulsion energy, on a row
// of its own whose status gives its wall time over the unconstrained one's. --replan times an
// anytime replan's stages instead (replan_benchmark.h; sizes default 50,200).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "replan_benchmark.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/planner.h"

using namespace uav_relay_planner;

namespace {

// A whole integer in [lo, hi], or a usage error naming the option (atoi read "abc" as 0 slots,
// which the scenario then refused as "slot_s ... got inf").
int parse_int(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
    std::fprintf(stderr, "relay_bench: error: %s: must be an integer in [%ld, %ld] (got '%s')\n", option.c_str(), lo, hi,
                 text.c_str());
    std::exit(2);
  }
  return static_cast<int>(v);
}

// "N,N,...": each N the number of slots, in [2, kMaxSlots] (validate_scene's range).
std::vector<int> parse_sizes(const std::string& list) {
  std::vector<int> sizes;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) sizes.push_back(parse_int("--sizes", item, 2, kMaxSlots));
  if (sizes.empty() || list.back() == ',') parse_int("--sizes", "", 2, kMaxSlots);  // "" or "100,"
  return sizes;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode_name = to_string(default_plan_mode()), sizes_list = "100,200,400,800,1600,3200";
  bool free_ends = false;
  int repeat = 1, concurrent = 1;
  double budget_fraction = 0.0;
  bool replan_bench = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--mode" && i + 1 < argc) mode_name = argv[++i];
    else if (arg == "--sizes" && i + 1 < argc) sizes_list = argv[++i];
    else if (arg == "--free") free_ends = true;
    else if (arg == "--replan") replan_bench = true;
    else if (arg == "--repeat" && i + 1 < argc) repeat = parse_int("--repeat", argv[++i], 1, 1000);
    else if (arg == "--concurrent" && i + 1 < argc) concurrent = parse_int("--concurrent", argv[++i], 1, 64);
    else if (arg == "--budget-fraction" && i + 1 < argc) budget_fraction = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: relay_bench [--mode %s] [--sizes N,N,...] [--free] [--repeat K] [--concurrent C] "
                   "[--budget-fraction F] [--replan]\n", mode_names("|").c_str());
      return 2;
    }
  }
  if (!(budget_fraction >= 0.0 && budget_fraction <= 10.0)) {
    std::fprintf(stderr, "relay_bench: error: --budget-fraction: must be a number in (0, 10] (got %g)\n", budget_fraction);
    return 2;
  }
  const std::vector<int> sizes = parse_sizes(sizes_list);  // before any solve
  const std::vector<int> replan_sizes = sizes_list == "100,200,400,800,1600,3200" ? std::vector<int>{50, 200} : sizes;
  try {
    if (replan_bench) return bench::replan_benchmark(replan_sizes, repeat);
    const PlanMode mode = parse_plan_mode(mode_name);
    // The fastest of `repeat` plans of `scenario`: its result, wall and CPU time.
    struct Timed {
      SolveResult r;
      double wall = 0.0, cpu = 0.0;
    };
    auto timed = [&](const Scenario& scenario) {
      Timed best;
      for (int k = 0; k < repeat; ++k) {
        const std::clock_t c0 = std::clock();
        const auto t0 = std::chrono::steady_clock::now();
        SolveResult run = plan_relay(scenario, PlannerOptions{}, mode);
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double c = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        if (k == 0 || w < best.wall) best = {std::move(run), w, c};
      }
      return best;
    };
    const bool batch = concurrent > 1;
    std::printf("| N | slot_s | mode | wall time [s] | cpu [s] | outer it. | Ipopt it. | avg secrecy [bps/Hz] | status |%s\n",
                batch ? " concurrent wall [s] | ratio | same result |" : "");
    std::printf("|---|---|---|---|---|---|---|---|---|%s\n", batch ? "---|---|---|" : "");
    for (int slots : sizes) {
      Scenario scenario;
      scenario.slot_s = scenario.horizon_s / slots;
      if (free_ends) { scenario.start.reset(); scenario.end.reset(); }
      const Timed plain = timed(scenario);
      const SolveResult& r = plain.r;
      const double wall = plain.wall;
      auto row = [&](const Timed& t, const std::string& label, const std::string& note) {
        std::printf("| %d | %g | %s | %.3f | %.3f | %d | %d | %.5f | %s%s%s |", slots, scenario.slot_s, label.c_str(), t.wall,
                    t.cpu, t.r.iterations, t.r.ipopt_iterations, t.r.evaluation.avg_secrecy_rate_bps_hz,
                    to_string(t.r.status).c_str(), t.r.success() ? "" : " (not feasible)", note.c_str());
      };
      row(plain, mode_name, "");
      if (batch) {
        std::vector<SolveResult> runs(concurrent);
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> threads;
        for (int k = 0; k < concurrent; ++k)
          threads.emplace_back([&, k] { runs[k] = plan_relay(scenario, PlannerOptions{}, mode); });
        for (std::thread& t : threads) t.join();
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        bool same = true;
        for (const SolveResult& run : runs)
          same = same && run.plan.x_m == r.plan.x_m && run.plan.y_m == r.plan.y_m &&
                 run.plan.relay_power_w == r.plan.relay_power_w && run.plan.source_power_w == r.plan.source_power_w &&
                 run.ipopt_iterations == r.ipopt_iterations;
        std::printf(" %.3f | %.2f | %s |", w, w / wall, same ? "yes" : "NO");
      }
      std::printf("\n");
      if (budget_fraction > 0.0 && r.success()) {
        Scenario budgeted = scenario;
        budgeted.max_energy_j = budget_fraction * r.evaluation.propulsion_energy_j;
        const Timed b = timed(budgeted);
        char label[96], note[96];
        std::snprintf(label, sizeof label, "%s, max_energy_j %.0f %% (%.0f J)", mode_name.c_str(), 100.0 * budget_fraction,
                      *budgeted.max_energy_j);
        std::snprintf(note, sizeof note, ", %.2fx the unconstrained time", b.wall / wall);
        row(b, label, note);
        std::printf("%s\n", batch ? " | | |" : "");
      }
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relay_bench: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
