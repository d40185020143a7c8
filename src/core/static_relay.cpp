// Static relaying (paper Sec. V-B benchmark): the UAV hovers at one point for the whole horizon.
// The point maximises the closed-form static secrecy rate (baselines.h); the reported plan comes
// from the DC power stage at that point, so its numbers are the package's like every other mode.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "uav_relay_planner/baselines.h"
#include "uav_relay_planner/channel.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/initial_plan.h"
#include "uav_relay_planner/limits.h"
#include "uav_relay_planner/plan_search.h"
#include "uav_relay_planner/problems/shared_blocks.h"

namespace uav_relay_planner {

namespace {

// Per-budget SNR of a ground node seen from the UAV at horizontal point q.
double unit_snr(const Scenario& s, const Vec3& node, const Vec2& q, double budget_w) {
  return budget_w * s.ref_snr() / GroundLink(node, s.altitude_m).distance_sq_m2(q);
}

// Largest per-budget SNR over the eavesdroppers at q.
double worst_eve_snr(const Scenario& s, const Vec2& q) {
  double e = 0.0;
  for (const Vec3& eve : s.eves) e = std::max(e, unit_snr(s, eve, q, s.relay_budget_w()));
  return e;
}

struct Scored {
  Vec2 point;
  double rate;
};

}  // namespace

Scenario free_endpoints(const Scenario& scenario) {
  Scenario copy = scenario;
  copy.start.reset();
  copy.end.reset();
  return copy;
}

double static_secrecy_rate(const Scenario& s, const Vec2& q) {
  const int slots = s.slots();
  if (slots < 2) return 0.0;
  const double spread = double(slots) / (slots - 1);  // each budget over N-1 active slots
  const double a = unit_snr(s, s.alice, q, s.source_budget_w());
  const double b = unit_snr(s, s.bob, q, s.relay_budget_w());
  const double e = worst_eve_snr(s, q);
  // The relay forwards what it receives, up to what its own budget carries (uniform is optimal).
  const double x = std::min(rate_bps_hz(a * spread), rate_bps_hz(b * spread));
  return (slots - 1) * detail::slot_secrecy(x, b, e) / slots;
}

StaticPoint find_static_point(const Scenario& s) {
  StaticPoint out;
  // Points in a no-fly zone or out of the flight area are never chosen.
  auto score = [&](const Vec2& q) {
    ++out.evaluations;
    if (s.has_airspace_limits() && !point_clear(s, q, kKeepOutMargin_m)) return -std::numeric_limits<double>::infinity();
    return static_secrecy_rate(s, q);
  };

  // Coarse grid over the bounding box of the ground nodes, expanded by max(H, 10 % of the diagonal).
  Vec2 lo(s.alice.x(), s.alice.y()), hi = lo;
  auto include = [&](const Vec3& p) {
    lo = lo.cwiseMin(Vec2(p.x(), p.y()));
    hi = hi.cwiseMax(Vec2(p.x(), p.y()));
  };
  include(s.bob);
  for (const Vec3& eve : s.eves) include(eve);
  const double margin = std::max(s.altitude_m, 0.1 * (hi - lo).norm());
  lo.array() -= margin;
  hi.array() += margin;
  constexpr int kCoarseCells = 400;  // along the longer side
  const double h = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / kCoarseCells;
  // Inside the coordinate range (limits.h) h > 0 and both counts are at most kCoarseCells + 1.
  const int nx = checked_count(std::ceil((hi.x() - lo.x()) / h), kCoarseCells + 1) + 1;
  const int ny = checked_count(std::ceil((hi.y() - lo.y()) / h), kCoarseCells + 1) + 1;
  if (nx < 1 || ny < 1)
    throw InputError("static: the hover grid over the ground nodes has no finite cell size (coordinates out of range)");
  std::vector<double> grid(size_t(nx) * ny);
  auto at = [&](int i, int j) { return Vec2(lo.x() + i * h, lo.y() + j * h); };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) grid[size_t(i) * ny + j] = score(at(i, j));

  // Local maxima of the coarse grid (ties kept), best first; refine a few of them.
  std::vector<Scored> peaks;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double v = grid[size_t(i) * ny + j];
      bool peak = true;
      for (int di = -1; di <= 1 && peak; ++di)
        for (int dj = -1; dj <= 1 && peak; ++dj) {
          const int ii = i + di, jj = j + dj;
          if ((di || dj) && ii >= 0 && jj >= 0 && ii < nx && jj < ny && grid[size_t(ii) * ny + jj] > v) peak = false;
        }
      if (peak) peaks.push_back({at(i, j), v});
    }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Scored& l, const Scored& r) { return l.rate > r.rate; });
  if (peaks.size() > 5) peaks.resize(5);

  // Local refinement: a 9 x 9 grid covering +-spacing around the best point, spacing / 4 each round,
  // down to 1 mm. The coarse peak lies within one coarse cell of the local maximum it belongs to.
  Scored best{peaks.front().point, -std::numeric_limits<double>::infinity()};
  for (Scored p : peaks) {
    for (double spacing = h; spacing > 1e-3; spacing /= 4.0) {
      const Vec2 centre = p.point;
      for (int di = -4; di <= 4; ++di)
        for (int dj = -4; dj <= 4; ++dj) {
          if (!di && !dj) continue;
          const Vec2 q = centre + Vec2(di, dj) * (spacing / 4.0);
          const double v = score(q);
          if (v > p.rate) p = {q, v};
        }
    }
    if (p.rate > best.rate) best = p;
  }
  out.point = best.point;
  out.avg_secrecy_rate_bps_hz = best.rate;
  return out;
}

Plan static_initial_plan(const Scenario& scenario, const Vec2& point) {
  Plan plan = hover_plan(scenario.slots(), point);
  set_equal_power(scenario, plan);
  return plan;
}

namespace detail {

// Written with expm1/log1p so small rates keep their digits.
double slot_secrecy(double x, double bob_snr, double eve_snr) {
  if (!(bob_snr > eve_snr) || x <= 0.0) return 0.0;
  return x - std::log1p(eve_snr / bob_snr * std::expm1(x * std::log(2.0))) / std::log(2.0);
}

SolveResult run_power_stage(const Scenario& free_scenario, const PlannerOptions& options,
                            const ProgressCallback& progress, const Plan& initial, const PowerMask& mask,
                            const std::string& what) {
  PlanSearch search(free_scenario, options, progress);
  search.set_power_mask(mask);
  search.start(initial);
  const StepOutcome outcome = search.run_stage(Stage::kPower, 1, options.max_inner_iterations);
  return search.finish(outcome, outcome == StepOutcome::kImproved, what);
}

}  // namespace detail

SolveResult plan_static(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress) {
  // The static relay ignores the scenario's start and end points, as in the paper: it is planned
  // and evaluated on a copy with free endpoints.
  const Scenario free_scenario = free_endpoints(scenario);
  validate(free_scenario);
  validate(options);
  const StaticPoint sp = find_static_point(free_scenario);
  char what[200];
  std::snprintf(what, sizeof what, "static point (%.2f, %.2f) m, closed-form rate %.6g bits/s/Hz%s",
                sp.point.x(), sp.point.y(), sp.avg_secrecy_rate_bps_hz,
                sp.avg_secrecy_rate_bps_hz > 0.0 ? "" : " (no point gives a positive secrecy rate)");
  return detail::run_power_stage(free_scenario, options, progress, static_initial_plan(free_scenario, sp.point),
                                 PowerMask{}, what);
}

}  // namespace uav_relay_planner
