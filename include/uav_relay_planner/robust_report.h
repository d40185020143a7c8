// How a plan fares when the eves are only known up to their uncertainty disks, beyond the
// evaluator's per-slot guarantee: the worst case for eves that stay at one point, and a Monte
// Carlo summary with the eves uniform in their disks. Both are at least the guarantee.
#pragma once

#include <vector>

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

struct RobustReportOptions {
  int monte_carlo_samples = 1000;  // K draws, every eve uniform in its disk
  unsigned seed = 1;               // Monte Carlo seed (std::mt19937_64)
  int rings = 4;                   // fixed worst case: radii sampled per disk (plus the centre)
  int ring_points = 32;            // fixed worst case: angles sampled per ring
  int refine_steps = 60;           // fixed worst case: pattern-search steps after the sampling
};

// Throws InputError naming the field when a count is < 1 (rings, ring_points, samples) or refine_steps < 0.
void validate(const RobustReportOptions& options);

struct FixedWorstCase {
  double avg_secrecy_rate_bps_hz = 0.0;  // the lowest secrecy rate found, eves held still
  std::vector<Vec3> eve_positions;       // where the eves are then (one per scenario eve)
  int evaluations = 0;                   // secrecy-rate evaluations spent
};

struct MonteCarloSummary {
  int samples = 0;
  unsigned seed = 0;
  double mean_bps_hz = 0.0;
  double p5_bps_hz = 0.0;   // 5th percentile (nearest rank)
  double p50_bps_hz = 0.0;  // median (nearest rank)
  double min_bps_hz = 0.0;
  double max_bps_hz = 0.0;
};

// Minimises the secrecy rate over fixed eve positions in the disks: per eve (in turn, two sweeps
// when several are uncertain) a polar sample of its disk, then a pattern search from the best sample.
FixedWorstCase fixed_position_worst_case(const Scenario& scenario, const Plan& plan, const RobustReportOptions& options = {});

MonteCarloSummary monte_carlo_secrecy(const Scenario& scenario, const Plan& plan, const RobustReportOptions& options = {});

}  // namespace uav_relay_planner
