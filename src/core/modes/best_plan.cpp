// The "best" mode (best_plan.h): a portfolio of the package's strategies, the best feasible plan kept.
#include "uav_relay_planner/modes/best_plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "uav_relay_planner/modes/baselines.h"
#include "uav_relay_planner/starts/baseline_plans.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/eve_disk.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/modes/multi_start.h"
#include "uav_relay_planner/modes/strategies.h"
#include "uav_relay_planner/search/plan_search.h"
#include "uav_relay_planner/search/repair.h"
#include "uav_relay_planner/search/run_clock.h"

namespace uav_relay_planner {

namespace {

using Clock = std::chrono::steady_clock;

// Lowest ref_snr_db validate(Scenario) accepts: continuation rungs stop there.
constexpr double kMinRefSnrDb = 0.0;

// The best feasible plan seen so far and a log of what each candidate gave.
class Portfolio {
 public:
  Portfolio(const Scenario& scenario, const PlannerOptions& options)
      : scenario_(scenario), options_(options), began_(Clock::now()) {}

  // Options for the next member: the time left of the portfolio's limit.
  PlannerOptions remaining() const {
    PlannerOptions o = options_;
    if (options_.time_limit_s > 0.0) o.time_limit_s = std::max(1e-3, options_.time_limit_s - elapsed_s());
    return o;
  }
  bool stopped() const {
    return cancelled_ || (options_.time_limit_s > 0.0 && elapsed_s() >= options_.time_limit_s);
  }
  bool have() const { return best_.success(); }
  const SolveResult& best() const { return best_; }
  double best_rate() const { return best_.evaluation.guaranteed_secrecy_rate_bits_per_hz; }

  // Keeps `r` if it is feasible on the scenario itself and strictly better than the best so far.
  void offer(const std::string& name, SolveResult r) {
    ipopt_iterations_ += r.ipopt_iterations;
    if (r.status == SolveStatus::kCancelled) cancelled_ = true;
    if (r.status == SolveStatus::kTimeLimit) timed_out_ = true;
    if (r.plan.slots() != scenario_.slots()) {
      log_ += " " + name + " none;";
      if (!have() && best_.message.empty()) best_ = std::move(r);  // keep the reason for "no plan"
      return;
    }
    r.evaluation = evaluate(scenario_, r.plan);  // the judge is the scenario itself
    char line[96];
    std::snprintf(line, sizeof line, " %s %.6g%s;", name.c_str(), r.evaluation.avg_guaranteed_secrecy_rate_bps_hz,
                  r.evaluation.feasible ? "" : " (infeasible)");
    log_ += line;
    if (!r.evaluation.feasible) return;
    if (r.status == SolveStatus::kInfeasible) r.status = SolveStatus::kConverged;
    if (!have() || r.evaluation.guaranteed_secrecy_rate_bits_per_hz > best_rate()) {
      record(name, r);
      best_ = std::move(r);
      winner_ = name;
    }
  }
  // Notes a member's cancellation or time-out without offering its plan (a plan of another scenario).
  void note(const SolveResult& r) {
    ipopt_iterations_ += r.ipopt_iterations;
    if (r.status == SolveStatus::kCancelled) cancelled_ = true;
    if (r.status == SolveStatus::kTimeLimit) timed_out_ = true;
  }
  // Offers a plan that no solver produced (a candidate built in closed form).
  void offer_plan(const std::string& name, const Plan& plan) {
    SolveResult r;
    r.plan = plan;
    r.status = SolveStatus::kConverged;
    r.message = name;
    offer(name, std::move(r));
  }

  SolveResult finish() {
    SolveResult r = best_;
    r.history = history_;
    r.iterate_plans = iterate_plans_;
    r.iterations = history_.empty() ? 0 : history_.back().outer;
    r.ipopt_iterations = ipopt_iterations_;
    r.solve_time_s = elapsed_s();
    if (!have()) return r;
    if (cancelled_) r.status = SolveStatus::kCancelled;
    else if (timed_out_) r.status = SolveStatus::kTimeLimit;
    else if (r.status == SolveStatus::kTimeLimit || r.status == SolveStatus::kCancelled) r.status = SolveStatus::kConverged;
    r.message = "best of the portfolio: " + winner_ + " (" + r.message + ");" + log_;
    if (!r.message.empty() && r.message.back() == ';') r.message.pop_back();
    return r;
  }

 private:
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - began_).count(); }

  // The history: the first feasible member's own (AO's: from its initial plan), then one row per
  // member that raised the best, numbered as further outer iterations.
  void record(const std::string& name, const SolveResult& r) {
    if (history_.empty() && !r.history.empty()) {
      history_ = r.history;
      iterate_plans_ = r.iterate_plans;
      for (IterateRecord& row : history_) {
        row.elapsed_s = std::min(row.elapsed_s, elapsed_s());
        if (row.member.empty()) row.member = name;
      }
      return;
    }
    IterateRecord row;
    row.outer = history_.empty() ? 0 : history_.back().outer + 1;
    row.stage = name;
    row.member = name;
    row.secrecy_rate_bits_per_hz = r.evaluation.secrecy_rate_bits_per_hz;
    row.avg_secrecy_rate_bps_hz = r.evaluation.avg_secrecy_rate_bps_hz;
    row.max_violation = r.evaluation.max_violation;
    row.feasible = r.evaluation.feasible;
    row.ipopt_iterations = r.ipopt_iterations;
    row.elapsed_s = elapsed_s();
    history_.push_back(row);
    if (options_.keep_iterate_plans) iterate_plans_.push_back(r.plan);
  }

  const Scenario& scenario_;
  PlannerOptions options_;
  Clock::time_point began_;
  SolveResult best_;
  std::vector<IterateRecord> history_;
  std::vector<Plan> iterate_plans_;
  std::string winner_, log_;
  int ipopt_iterations_ = 0;
  bool cancelled_ = false, timed_out_ = false;
};

Plan silent(Plan plan) {
  std::fill(plan.source_power_w.begin(), plan.source_power_w.end(), 0.0);
  std::fill(plan.relay_power_w.begin(), plan.relay_power_w.end(), 0.0);
  return plan;
}

// Slots where the strongest eve's gain from the UAV (at its disk's worst case) is at least Bob's.
std::vector<bool> overheard_slots(const Scenario& scenario, const Plan& plan) {
  const GroundLink bob(scenario.bob, scenario.altitude_m);
  std::vector<EveDisk> eves;
  for (size_t k = 0; k < scenario.eves.size(); ++k) eves.emplace_back(scenario, k);
  std::vector<bool> overheard(plan.slots(), false);
  for (int n = 0; n < plan.slots(); ++n) {
    const Vec2 q = plan.position(n);
    for (const EveDisk& eve : eves)
      if (eve.worst_distance_sq_m2(q) <= bob.distance_sq_m2(q)) overheard[n] = true;
  }
  return overheard;
}

// The scenario with every budget and the reference SNR lowered by `db`: in budget units (the
// variables of every subproblem) the same problem at an SNR lower by `db`.
Scenario lowered(const Scenario& scenario, double db) {
  Scenario s = scenario;
  s.ref_snr_db -= db;
  return s;
}

// A plan of a scenario with ref_snr_db lowered by `db`, as a plan of the scenario itself with the
// same rates: every power scaled down by 10^(-db/10) (so budgets still hold and causality is unchanged).
Plan raised(Plan plan, double db) {
  const double factor = std::pow(10.0, -db / 10.0);
  for (double& p : plan.source_power_w) p *= factor;
  for (double& p : plan.relay_power_w) p *= factor;
  return plan;
}

// Progress rows named by the member that computes them (the action feedback says whose rate it is;
// a member inside another, e.g. AO on the coarse mesh, is "coarse mesh: ao").
ProgressCallback as_member(const ProgressCallback& progress, const std::string& member) {
  if (!progress) return progress;
  return [progress, member](const IterateRecord& rec) {
    IterateRecord row = rec;
    row.member = row.member.empty() ? member : member + ": " + row.member;
    return progress(row);
  };
}

// The exact improvements on the portfolio's best: silence the overheard relay slots, then re-solve
// the powers at that trajectory with those slots kept silent.
void improve_exactly(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress) {
  if (!portfolio.have() || portfolio.stopped()) return;
  const Plan base = portfolio.best().plan;
  portfolio.offer_plan("silenced", silence_overheard_relay(scenario, base));
  PowerMask mask;
  mask.relay_may_send = overheard_slots(scenario, base);
  mask.relay_may_send.flip();
  const PlannerOptions o = portfolio.remaining();
  PlanSearch search(scenario, o, as_member(progress, "power re-solve"));
  search.set_power_mask(mask);
  search.start(portfolio.best().plan);
  const StepOutcome outcome = search.run_stage(Stage::kPower, 1, o.max_inner_iterations);
  portfolio.offer("power re-solve", search.finish(outcome, outcome == StepOutcome::kImproved, "masked power re-solve"));
}

// One joint NLP step from the portfolio's best (PlanSearch keeps the start if it is not better).
void joint_step(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress) {
  if (!portfolio.have() || portfolio.stopped()) return;
  PlanSearch search(scenario, portfolio.remaining(), as_member(progress, "joint"));
  search.start(portfolio.best().plan);
  search.step(Stage::kJoint, 1, 1);
  portfolio.offer("joint", search.finish(SolveStatus::kConverged, "joint NLP from the best plan"));
}

// AO at `scenario` from `start`.
SolveResult polish(const Scenario& scenario, const PlannerOptions& options, const Plan& start,
                   const ProgressCallback& progress) {
  return improve_plan(scenario, options, &run_alternating, start, progress);
}

// AO (mode ao) at `scenario` from its usual starting plans, as plan_relay() would run it.
SolveResult ao_from_starts(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress) {
  validate(scenario);
  return plan_from_starts(scenario, options, &run_alternating, progress, RunClock(options));
}

// Continuation: AO from the usual starts at the lowest rung, then each rung's plan carried up one
// rung (same rates) and polished by AO there, up to the scenario itself.
void continuation(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress) {
  std::optional<Plan> carried;  // the last rung's plan, as a plan of the current rung
  for (int k = kContinuationRungs; k >= 0 && !portfolio.stopped(); --k) {
    if (scenario.ref_snr_db - k * kContinuationStepDb < kMinRefSnrDb) continue;  // below the valid range
    const Scenario rung = lowered(scenario, k * kContinuationStepDb);
    const ProgressCallback named = as_member(progress, "continuation (" + format_number(rung.ref_snr_db) + " dB)");
    SolveResult r = carried ? polish(rung, portfolio.remaining(), *carried, named)
                            : ao_from_starts(rung, portfolio.remaining(), named);
    if (k == 0) {
      if (carried) portfolio.offer_plan("carried", *carried);
      portfolio.offer("continuation", std::move(r));
      break;
    }
    portfolio.note(r);
    if (r.success()) carried = raised(r.plan, kContinuationStepDb);
    else if (carried) carried = raised(*carried, kContinuationStepDb);
  }
}

void baselines(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress) {
  if (scenario.start || scenario.end || portfolio.stopped()) return;
  portfolio.offer("static", plan_static(scenario, portfolio.remaining(), as_member(progress, "static")));
  if (!portfolio.stopped())
    portfolio.offer("ferry", plan_ferry(scenario, portfolio.remaining(), as_member(progress, "ferry")));
}

// The coarse mesh's scenario: kCoarseSlots slots over the same horizon.
std::optional<Scenario> coarse_scenario(const Scenario& fine) {
  Scenario coarse = fine;
  coarse.slot_s = fine.horizon_s / kCoarseSlots;
  // A carried state's information is in per-slot rate sums: the same bits fill fewer, longer slots.
  if (coarse.initial_state) coarse.initial_state->rescale_information(fine.slot_s / coarse.slot_s);
  try {
    validate(coarse);
  } catch (const InputError&) {
    return std::nullopt;
  }
  return coarse;
}

void portfolio_on_mesh(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress,
                       const Plan* initial);

// Large N: the portfolio on the coarse mesh, interpolated, feasibility restored, polished by AO.
void mesh_continuation(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress) {
  const std::optional<Scenario> coarse = coarse_scenario(scenario);
  if (!coarse || portfolio.stopped()) return;
  Portfolio coarse_portfolio(*coarse, portfolio.remaining());
  portfolio_on_mesh(*coarse, coarse_portfolio, as_member(progress, "coarse mesh"), nullptr);
  const SolveResult coarse_best = coarse_portfolio.finish();
  portfolio.note(coarse_best);
  if (!coarse_best.success()) return;
  Plan fine = interpolate_plan(*coarse, coarse_best.plan, scenario);
  if (evaluate(scenario, fine).violations.max() > 0.0) scale_relay_power_to_feasible(scenario, fine);
  portfolio.offer_plan("interpolated", fine);
  if (!portfolio.stopped())
    portfolio.offer("mesh", polish(scenario, portfolio.remaining(), fine, as_member(progress, "mesh")));
}

// The whole portfolio on `scenario`'s own slots (the coarse mesh first above kMeshSlots).
void portfolio_on_mesh(const Scenario& scenario, Portfolio& portfolio, const ProgressCallback& progress,
                       const Plan* initial) {
  portfolio.offer("ao", ao_from_starts(scenario, portfolio.remaining(), as_member(progress, "ao")));
  if (portfolio.have()) portfolio.offer_plan("silent", silent(portfolio.best().plan));
  if (initial && !portfolio.stopped())
    portfolio.offer("ao from the given plan",
                    polish(scenario, portfolio.remaining(), *initial, as_member(progress, "ao from the given plan")));
  baselines(scenario, portfolio, progress);
  if (scenario.slots() > kMeshSlots) {
    mesh_continuation(scenario, portfolio, progress);
  } else {
    if (!portfolio.stopped()) continuation(scenario, portfolio, progress);
    joint_step(scenario, portfolio, progress);
  }
  improve_exactly(scenario, portfolio, progress);
}

}  // namespace

Plan silence_overheard_relay(const Scenario& scenario, const Plan& plan) {
  Plan out = plan;
  const std::vector<bool> overheard = overheard_slots(scenario, plan);
  for (int n = 0; n < out.slots(); ++n)
    if (overheard[n]) out.relay_power_w[n] = 0.0;
  return out;
}

namespace {

// Fine-time duration of each coarse move so that the fine flight (fine.moves() * fine.slot_s) takes
// the same path: a uniform stretch when it is longer; else the slow moves are compressed to at
// least a common fraction `alpha` of a coarse slot (moves at full speed keep theirs), so no fine
// move exceeds V.
std::vector<double> move_durations_s(const std::vector<Vec2>& path, const Scenario& coarse, const Scenario& fine) {
  const double coarse_total = coarse.moves() * coarse.slot_s, fine_total = fine.moves() * fine.slot_s;
  std::vector<double> speed_fraction(path.size() - 1);  // |move| / V in [0, 1]
  for (size_t i = 0; i + 1 < path.size(); ++i)
    speed_fraction[i] = std::min(1.0, (path[i + 1] - path[i]).norm() / coarse.step_m());
  auto durations = [&](double alpha) {
    std::vector<double> d(speed_fraction.size());
    for (size_t i = 0; i < d.size(); ++i) d[i] = coarse.slot_s * std::max(speed_fraction[i], alpha);
    return d;
  };
  auto total = [](const std::vector<double>& d) {
    double t = 0.0;
    for (double v : d) t += v;
    return t;
  };
  std::vector<double> d = durations(1.0);
  if (fine_total >= coarse_total || d.empty()) {
    for (double& v : d) v *= coarse_total > 0.0 ? fine_total / coarse_total : 1.0;
    return d;
  }
  double low = 0.0, high = 1.0;  // total(durations(alpha)) is increasing in alpha
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (total(durations(mid)) > fine_total ? high : low) = mid;
  }
  d = durations(low);
  const double scale = fine_total / std::max(total(d), 1e-300);  // >= 1 up to rounding: exact fit
  for (double& v : d) v *= scale;
  return d;
}

}  // namespace

Plan interpolate_plan(const Scenario& coarse_scenario, const Plan& coarse, const Scenario& fine_scenario) {
  // The coarse flown path, and when the fine flight passes each of its points.
  const std::vector<Vec2> path = flown_path(coarse_scenario, coarse);
  const int fine_slots = fine_scenario.slots(), coarse_slots = coarse.slots();
  const int fine_offset = fine_scenario.start ? 1 : 0, coarse_offset = coarse_scenario.start ? 1 : 0;
  std::vector<double> at_s{0.0};
  if (path.size() > 1)
    for (double d : move_durations_s(path, coarse_scenario, fine_scenario)) at_s.push_back(at_s.back() + d);
  Plan fine = hover_plan(fine_slots, path.front());
  size_t i = 0;
  for (int n = 0; n < fine_slots; ++n) {
    const double t = (n + fine_offset) * fine_scenario.slot_s;
    while (i + 2 < at_s.size() && at_s[i + 1] < t) ++i;
    const double span = i + 1 < at_s.size() ? at_s[i + 1] - at_s[i] : 0.0;
    const double f = span > 0.0 ? std::clamp((t - at_s[i]) / span, 0.0, 1.0) : 0.0;
    const Vec2 to = i + 1 < path.size() ? path[i + 1] : path[i];
    fine.set_position(n, path[i] + f * (to - path[i]));
    // Powers from the coarse slot nearest in flight (path point i or i + 1).
    const int j = std::clamp(static_cast<int>(i) + (f > 0.5 ? 1 : 0) - coarse_offset, 0, coarse_slots - 1);
    fine.source_power_w[n] = n + 1 < fine_slots ? coarse.source_power_w[j] : 0.0;
    fine.relay_power_w[n] = n > 0 ? coarse.relay_power_w[j] : 0.0;
  }
  auto cap_budget = [fine_slots](std::vector<double>& p, double budget_w) {
    double sum = 0.0;
    for (double v : p) sum += v;
    const double limit = fine_slots * budget_w * (1.0 - 1e-12);
    if (sum > limit)
      for (double& v : p) v *= limit / sum;
  };
  cap_budget(fine.source_power_w, fine_scenario.source_budget_w());
  cap_budget(fine.relay_power_w, fine_scenario.relay_budget_w());
  return fine;
}

SolveResult plan_best(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress,
                      const Plan* initial) {
  validate(scenario);
  validate(options);
  Portfolio portfolio(scenario, options);
  portfolio_on_mesh(scenario, portfolio, progress, initial);
  return portfolio.finish();
}

}  // namespace uav_relay_planner
