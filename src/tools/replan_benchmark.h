// relay_bench --replan: the time from a moved eve to a replanned mission, per stage of an anytime
// replan (issue 21). The paper mission is planned in `best` mode (not timed), eve 0 moves
// `move_m` toward the rest of the path, the splice is at `splice_s` of mission time; each row is
// one replan() of the remaining slots, timed (the fastest of `repeat`).
//   relay_bench --replan [--sizes 50,200] [--repeat K]
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/replan/splice.h"

namespace uav_relay_planner {
namespace bench {

// Eve moved `distance_m` toward the nearest of the plan's positions from slot `from` on.
inline Vec3 eve_moved_toward_path(const Vec3& eve, const Plan& plan, int from, double distance_m) {
  Vec2 nearest(plan.x_m[from], plan.y_m[from]);
  for (int n = from; n < plan.slots(); ++n) {
    const Vec2 q(plan.x_m[n], plan.y_m[n]);
    if ((q - eve.head<2>()).norm() < (nearest - eve.head<2>()).norm()) nearest = q;
  }
  const Vec2 step = (nearest - eve.head<2>()).normalized() * distance_m;
  return Vec3(eve.x() + step.x(), eve.y() + step.y(), eve.z());
}

struct ReplanStage {
  const char* label;
  PlanMode mode;
  int max_outer_iterations;  // 0 = the options' own
};

// The anytime replan's stages, as planner_node runs them (replanner.cpp): a short AO first, then
// the full mode.
inline int replan_benchmark(const std::vector<int>& sizes, int repeat, double splice_s = 50.0, double move_m = 300.0) {
  const std::vector<ReplanStage> stages = {
      {"first (ao, 1 outer iteration)", PlanMode::kAlternating, 1}, {"ao", PlanMode::kAlternating, 0}, {"best", PlanMode::kBest, 0}};
  std::printf("| N | stage | wall time [s] | cpu [s] | avg secrecy [bps/Hz] | candidate | status |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const int slots : sizes) {
    Scenario mission;
    mission.slot_s = mission.horizon_s / slots;
    const SolveResult first = plan_relay(mission, PlannerOptions{}, PlanMode::kBest);
    const int kept = kept_slots_at(mission, splice_s);
    Scenario moved = mission;
    moved.eves[0] = eve_moved_toward_path(mission.eves[0], first.plan, kept, move_m);
    const Evaluation keep = evaluate(moved, first.plan);
    std::printf("| %d | keep the old plan (moved eve) | - | - | %.5f | - | %s |\n", slots, keep.avg_secrecy_rate_bps_hz,
                keep.feasible ? "feasible" : "infeasible");
    for (const ReplanStage& stage : stages) {
      PlannerOptions options;
      if (stage.max_outer_iterations > 0) options.max_outer_iterations = stage.max_outer_iterations;
      double wall = 0.0, cpu = 0.0;
      ReplanResult r;
      for (int k = 0; k < std::max(1, repeat); ++k) {
        const std::clock_t c0 = std::clock();
        const auto t0 = std::chrono::steady_clock::now();
        ReplanResult run = replan(moved, first.plan, kept, options, stage.mode);
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double c = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        if (k == 0 || w < wall) {
          wall = w;
          cpu = c;
          r = std::move(run);
        }
      }
      std::printf("| %d | %s | %.3f | %.3f | %.5f | %s | %s%s |\n", slots, stage.label, wall, cpu,
                  r.mission.evaluation.avg_secrecy_rate_bps_hz, r.chosen.c_str(), to_string(r.mission.status).c_str(),
                  r.mission.success() ? "" : " (not feasible)");
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace bench
}  // namespace uav_relay_planner
