#include "uav_relay_planner/robust_report.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "uav_relay_planner/evaluator.h"

namespace uav_relay_planner {
namespace {

const double kPi = std::acos(-1.0);

// The point `offset` from the eve's estimate, pulled back onto its disk.
Vec3 in_disk(const Scenario& s, size_t k, const Vec2& offset) {
  const double r = s.eve_radius_m(k);
  const double len = offset.norm();
  const Vec2 o = len > r ? Vec2(offset * (r / len)) : offset;
  return s.eves[k] + Vec3(o.x(), o.y(), 0.0);
}

// Nearest-rank percentile of sorted values.
double percentile(const std::vector<double>& sorted, double p) {
  const size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * sorted.size()));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

void validate(const RobustReportOptions& o) {
  if (o.monte_carlo_samples < 1) throw InputError("monte_carlo_samples", "must be an integer >= 1");
  if (o.rings < 1) throw InputError("rings", "must be an integer >= 1");
  if (o.ring_points < 1) throw InputError("ring_points", "must be an integer >= 1");
  if (o.refine_steps < 0) throw InputError("refine_steps", "must be an integer >= 0");
}

FixedWorstCase fixed_position_worst_case(const Scenario& s, const Plan& plan, const RobustReportOptions& o) {
  validate(o);
  FixedWorstCase out;
  out.eve_positions = s.eves;
  double best = secrecy_rate_at(s, plan, out.eve_positions);
  out.evaluations = 1;
  auto rate_with = [&](size_t k, const Vec3& p) {
    std::vector<Vec3> eves = out.eve_positions;
    eves[k] = p;
    ++out.evaluations;
    return secrecy_rate_at(s, plan, eves);
  };
  auto try_point = [&](size_t k, const Vec3& p) {
    const double v = rate_with(k, p);
    if (v < best) {
      best = v;
      out.eve_positions[k] = p;
      return true;
    }
    return false;
  };
  int uncertain = 0;
  for (size_t k = 0; k < s.eves.size(); ++k) uncertain += s.eve_radius_m(k) > 0.0;
  const int sweeps = uncertain > 1 ? 2 : 1;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (size_t k = 0; k < s.eves.size(); ++k) {
      const double r = s.eve_radius_m(k);
      if (r <= 0.0) continue;
      for (int i = 1; i <= o.rings; ++i)
        for (int j = 0; j < o.ring_points; ++j) {
          const double angle = 2.0 * kPi * j / o.ring_points;
          try_point(k, in_disk(s, k, (r * i / o.rings) * Vec2(std::cos(angle), std::sin(angle))));
        }
      // Pattern search in the plane, each trial pulled back onto the disk.
      double step = r / o.rings;
      for (int it = 0; it < o.refine_steps && step > 1e-6 * r; ++it) {
        const Vec3 at = out.eve_positions[k];
        const Vec2 offset(at.x() - s.eves[k].x(), at.y() - s.eves[k].y());
        bool moved = false;
        for (int j = 0; j < 8 && !moved; ++j) {
          const double angle = 2.0 * kPi * j / 8.0;
          moved = try_point(k, in_disk(s, k, offset + step * Vec2(std::cos(angle), std::sin(angle))));
        }
        if (!moved) step *= 0.5;
      }
    }
  }
  out.avg_secrecy_rate_bps_hz = best / s.slots();
  return out;
}

MonteCarloSummary monte_carlo_secrecy(const Scenario& s, const Plan& plan, const RobustReportOptions& o) {
  validate(o);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> rates;
  rates.reserve(o.monte_carlo_samples);
  std::vector<Vec3> eves = s.eves;
  for (int i = 0; i < o.monte_carlo_samples; ++i) {
    for (size_t k = 0; k < s.eves.size(); ++k) {
      // Uniform in area: radius r sqrt(u).
      const double rho = s.eve_radius_m(k) * std::sqrt(unit(rng)), angle = 2.0 * kPi * unit(rng);
      eves[k] = s.eves[k] + Vec3(rho * std::cos(angle), rho * std::sin(angle), 0.0);
    }
    rates.push_back(secrecy_rate_at(s, plan, eves) / s.slots());
  }
  std::sort(rates.begin(), rates.end());
  MonteCarloSummary m;
  m.samples = o.monte_carlo_samples;
  m.seed = o.seed;
  double sum = 0.0;
  for (double v : rates) sum += v;
  m.mean_bps_hz = sum / rates.size();
  m.p5_bps_hz = percentile(rates, 5.0);
  m.p50_bps_hz = percentile(rates, 50.0);
  m.min_bps_hz = rates.front();
  m.max_bps_hz = rates.back();
  return m;
}

}  // namespace uav_relay_planner
