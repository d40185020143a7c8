#include "uav_relay_planner/campaign/metamorphic.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "uav_relay_planner/modes/best_plan.h"
#include "uav_relay_planner/evaluator.h"

namespace uav_relay_planner {

Scenario random_scenario(unsigned seed, const RandomScenarioOptions& o) {
  std::mt19937 rng(seed);
  auto uniform = [&rng](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Scenario s;
  const double distance = uniform(o.min_distance_m, o.max_distance_m), bearing = uniform(-M_PI, M_PI);
  const Vec2 axis(std::cos(bearing), std::sin(bearing)), normal(-axis.y(), axis.x());
  s.alice = Vec3::Zero();
  s.bob = Vec3(distance * axis.x(), distance * axis.y(), 0.0);
  const int eves = std::uniform_int_distribution<int>(1, 3)(rng);
  s.eves.clear();
  for (int k = 0; k < eves; ++k) {
    const Vec2 e = uniform(-0.2, 1.2) * distance * axis + uniform(-0.6, 0.6) * distance * normal;
    s.eves.emplace_back(e.x(), e.y(), 0.0);
  }
  const int slots = std::uniform_int_distribution<int>(o.min_slots, o.max_slots)(rng);
  s.horizon_s = std::round(uniform(0.6, 2.5) * distance / s.max_speed_mps);
  s.slot_s = s.horizon_s / slots;
  s.source_power_dbm = uniform(0.0, o.max_budget_dbm);
  s.relay_power_dbm = uniform(0.0, o.max_budget_dbm);
  const bool fixed = uniform(0.0, 1.0) < 0.5;
  const Vec2 start = 0.1 * distance * normal, end = distance * axis + 0.1 * distance * normal;
  if (fixed && (end - start).norm() <= 0.9 * (slots + 1) * s.step_m()) {
    s.start = start;
    s.end = end;
  } else {
    s.start.reset();
    s.end.reset();
  }
  validate(s);
  return s;
}

std::string RelationReport::failures() const {
  std::string out;
  char line[160];
  for (const Relation& r : relations) {
    if (r.holds) continue;
    std::snprintf(line, sizeof line, "%s%s: %.10g < %.10g", out.empty() ? "" : "; ", r.name.c_str(), r.result, r.bound);
    out += line;
  }
  return out;
}

namespace {

double relation_tolerance(double bound) { return kRelationAbsTolerance + kRelationRelTolerance * std::abs(bound); }

// A plan's average secrecy rate, -inf when it failed (so any relation on it breaks).
double rate_of(const SolveResult& r) { return r.success() ? r.evaluation.avg_secrecy_rate_bps_hz : -INFINITY; }

// The rate `mode` gives on `s`, or nothing when `s` lies outside the valid input range (validate):
// a variant that is not a valid scenario is not checked.
std::optional<double> variant_rate(const Scenario& s, const PlannerOptions& options, PlanMode mode) {
  try {
    validate(s);
  } catch (const InputError&) {
    return std::nullopt;
  }
  return rate_of(plan_relay(s, options, mode));
}

// One sweep as one relation: `set(s, value)` applied for each value in turn; the worst step named.
template <typename Set>
Relation sweep_relation(const std::string& name, const Scenario& scenario, const PlannerOptions& options, PlanMode mode,
                        const std::vector<double>& values, const Set& set) {
  Relation worst{name, 0.0, 0.0, true};
  double worst_margin = INFINITY;
  std::optional<double> previous;
  for (double value : values) {
    Scenario s = scenario;
    set(s, value);
    const std::optional<double> planned = variant_rate(s, options, mode);
    if (!planned) continue;
    const double rate = *planned;
    if (previous) {
      const double margin = rate - (*previous - relation_tolerance(*previous));
      if (margin < worst_margin) {
        worst_margin = margin;
        worst.result = rate;
        worst.bound = *previous;
      }
    }
    previous = rate;
  }
  worst.holds = !(worst_margin < 0.0);
  return worst;
}

std::vector<double> steps(double from, double to, double step) {
  std::vector<double> out;
  for (double v = from; v <= to + 1e-9; v += step) out.push_back(v);
  return out;
}

}  // namespace

std::vector<Relation> check_sweep_relations(const Scenario& scenario, const PlannerOptions& options, PlanMode mode) {
  return {sweep_relation("ref_snr_db 80..200 dB non-decreasing", scenario, options, mode, steps(80.0, 200.0, 10.0),
                         [](Scenario& s, double db) { s.ref_snr_db = db; }),
          sweep_relation("both budgets -20..60 dBm non-decreasing", scenario, options, mode, steps(-20.0, 60.0, 10.0),
                         [](Scenario& s, double dbm) { s.source_power_dbm = s.relay_power_dbm = dbm; })};
}

RelationReport check_relations(const Scenario& scenario, const PlannerOptions& options, PlanMode mode) {
  RelationReport report;
  auto add = [&report](const std::string& name, double result, double bound) {
    report.relations.push_back({name, result, bound, !(result < bound - relation_tolerance(bound))});
  };
  const SolveResult base = plan_relay(scenario, options, mode);
  report.base_feasible = base.success();
  report.base_rate_bps_hz = rate_of(base);
  const double r0 = report.base_rate_bps_hz;
  report.relations.push_back({"base feasible", r0, 0.0, base.success()});
  add("base >= 0 (silent relay)", r0, 0.0);
  if (base.success())
    add("base >= relay silenced where overheard", r0,
        evaluate(scenario, silence_overheard_relay(scenario, base.plan)).avg_secrecy_rate_bps_hz);
  auto variant = [&](const std::string& name, const Scenario& s) {
    if (const std::optional<double> r = variant_rate(s, options, mode)) add(name, *r, r0);
  };
  Scenario more_budget = scenario;
  more_budget.source_power_dbm += 10.0;
  more_budget.relay_power_dbm += 10.0;
  variant("budgets+10dB >= base", more_budget);
  Scenario faster = scenario;
  faster.max_speed_mps *= 1.5;
  variant("speed x1.5 >= base", faster);
  Scenario more_snr = scenario;
  more_snr.ref_snr_db += 20.0;
  variant("ref_snr+20dB >= base", more_snr);
  if (!scenario.start && !scenario.end) {
    add("base >= static", r0, rate_of(plan_relay(scenario, options, PlanMode::kStatic)));
    add("base >= ferry", r0, rate_of(plan_relay(scenario, options, PlanMode::kFerry)));
  }
  return report;
}

}  // namespace uav_relay_planner
