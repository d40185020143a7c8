// The "best" mode (best_plan.h): a portfolio of the package's strategies, the best feasible plan kept.
#include "uav_relay_planner/modes/best_plan.h"

#include <algorithm>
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
#include "uav_relay_planner/search/run_context.h"

namespace uav_relay_planner {

namespace {

// Lowest ref_snr_db validate(Scenario) accepts: continuation rungs stop there.
constexpr double kMinRefSnrDb = 0.0;

// The best feasible plan seen so far and a log of what each candidate gave. Every member runs
// as a part of the one planning run (`run`): its clock and cancellation stop them all.
class Portfolio {
 public:
  Portfolio(const Scenario& scenario, const PlannerOptions& options, const RunContext& run)
      : scenario_(scenario), options_(options), run_(run) {}

  const PlannerOptions& options() const { return options_; }
  bool stopped() const { return cancelled_ || run_.should_stop(); }
  bool have() const { return best_.success(); }
  const SolveResult& best() const { return best_; }
  double best_rate() const { return best_.evaluation.guaranteed_secrecy_rate_bits_per_hz; }

  // Keeps `r` if it succeeded on the scenario itself (feasible there, and not reported infeasible
  // by its member) and is strictly better than the best so far. Its status stays as it is.
  void offer(const std::string& name, SolveResult r) {
    note(r);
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
    if (!r.success()) return;
    if (!have() || r.evaluation.guaranteed_secrecy_rate_bits_per_hz > best_rate()) {
      record(name, r);
      best_ = std::move(r);
      winner_ = name;
    }
  }
  // Whether the run has stopped before `name` could run. If so, `name` is skipped and the result
  // says so: a run that left members out was cut, whichever member won.
  bool stopped_before(const std::string& name) {
    if (!stopped()) return false;
    (cancelled_ || run_.cancelled() ? cancelled_ : timed_out_) = true;
    log_ += " " + name + " not run;";
    return true;
  }
  const std::string& winner() const { return winner_; }
  void note_skipped(const std::string& name, const std::string& why) { log_ += " " + name + " skipped (" + why + ");"; }
  // Notes a rung of the ladder below: its work and status, and what it gave, in the log.
  void note_rung(const std::string& name, const SolveResult& rung, const std::string& rung_winner) {
    note(rung);
    char line[128];
    std::snprintf(line, sizeof line, " %s: %s %.6g;", name.c_str(), rung.success() ? rung_winner.c_str() : "no plan",
                  rung.success() ? rung.evaluation.avg_guaranteed_secrecy_rate_bps_hz : 0.0);
    log_ += line;
  }
  // Notes a member's iterations and its cancellation or time-out (also of a plan not offered:
  // one of another scenario).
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

  // The best plan with the portfolio's history. A run that was cancelled or timed out says so,
  // whichever member won; else the winner's own status stands.
  SolveResult finish() {
    SolveResult r = best_;
    r.history = history_;
    r.iterate_plans = iterate_plans_;
    r.iterations = history_.empty() ? 0 : history_.back().outer;
    r.ipopt_iterations = ipopt_iterations_;
    r.solve_time_s = run_.elapsed_s();
    if (!have()) return r;
    if (cancelled_) r.status = SolveStatus::kCancelled;
    else if (timed_out_) r.status = SolveStatus::kTimeLimit;
    r.message = "best of the portfolio: " + winner_ + " (" + r.message + ");" + log_;
    if (!r.message.empty() && r.message.back() == ';') r.message.pop_back();
    return r;
  }

 private:
  // The history: the first feasible member's own (AO's: from its initial plan), then one row per
  // member that raised the best, numbered as further outer iterations.
  void record(const std::string& name, const SolveResult& r) {
    if (history_.empty() && !r.history.empty()) {
      history_ = r.history;
      iterate_plans_ = r.iterate_plans;
      for (IterateRecord& row : history_)
        if (row.member.empty()) row.member = name;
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
    row.elapsed_s = run_.elapsed_s();
    history_.push_back(row);
    if (options_.keep_iterate_plans) iterate_plans_.push_back(r.plan);
  }

  const Scenario& scenario_;
  PlannerOptions options_;
  RunContext run_;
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

// What a portfolio member runs on: the scenario of this mesh, the portfolio so far and the run
// (its progress rows are named by the member: the action feedback says whose rate it is; a
// member inside another, e.g. AO on the coarse mesh, is "coarse mesh: ao"); `initial` is the
// caller's starting plan (may be null).
struct Mesh {
  const Scenario& scenario;
  Portfolio& portfolio;
  const RunContext& run;
  const Plan* initial;
  const Plan* rung_below = nullptr;  // the ladder's rung below: its best, carried up (null: none)
  const Plan* rung_below_as_planned = nullptr;  // the same with the powers it had there
};

// AO at `scenario` from `start`.
SolveResult polish(const Scenario& scenario, const PlannerOptions& options, const Plan& start, const RunContext& run) {
  return improve_plan(scenario, options, &run_alternating, start, run);
}

// AO (mode ao) at `scenario` from its usual starting plans, as plan_relay() would run it.
SolveResult ao_from_starts(const Scenario& scenario, const PlannerOptions& options, const RunContext& run) {
  validate(scenario);
  return plan_from_starts(scenario, options, &run_alternating, run);
}

void ao_member(const Mesh& m, const char* name) {
  m.portfolio.offer(name, ao_from_starts(m.scenario, m.portfolio.options(), m.run.as_member(name)));
}

void silent_member(const Mesh& m, const char* name) {
  if (m.portfolio.have()) m.portfolio.offer_plan(name, silent(m.portfolio.best().plan));
}

void given_plan_member(const Mesh& m, const char* name) {
  m.portfolio.offer(name, polish(m.scenario, m.portfolio.options(), *m.initial, m.run.as_member(name)));
}

void static_member(const Mesh& m, const char* name) {
  m.portfolio.offer(name, plan_static(m.scenario, m.portfolio.options(), m.run.as_member(name)));
}

void ferry_member(const Mesh& m, const char* name) {
  m.portfolio.offer(name, plan_ferry(m.scenario, m.portfolio.options(), m.run.as_member(name)));
}

// AO's options at a rung `rungs_below` the scenario: below it AO stops at a looser relative gain
// (kRungRelativeTolerance), since only the shape of a lower rung's plan is carried up and the rungs
// above polish it; the scenario's own rung keeps the caller's tolerance.
PlannerOptions rung_options(const PlannerOptions& options, int rungs_below) {
  PlannerOptions o = options;
  if (rungs_below > 0) o.relative_tolerance = std::max(o.relative_tolerance, kRungRelativeTolerance);
  return o;
}

// Continuation: AO from the usual starts at the lowest rung, then each rung's plan carried up one
// rung (same rates) and polished by AO there, up to the scenario itself.
void continuation_member(const Mesh& m, const char* name) {
  const Scenario& scenario = m.scenario;
  Portfolio& portfolio = m.portfolio;
  std::optional<Plan> carried;  // the last rung's plan, as a plan of the current rung
  for (int k = kContinuationRungs; k >= 0; --k) {
    if (scenario.ref_snr_db - k * kContinuationStepDb < kMinRefSnrDb) continue;  // below the valid range
    const Scenario rung = lowered(scenario, k * kContinuationStepDb);
    const std::string rung_name = std::string(name) + " (" + format_number(rung.ref_snr_db) + " dB)";
    if (portfolio.stopped_before(rung_name)) {
      // A stopped run still gets the highest rung's plan, carried up to the scenario.
      if (carried) portfolio.offer_plan("carried", raised(*carried, k * kContinuationStepDb));
      break;
    }
    const RunContext named = m.run.as_member(rung_name);
    const PlannerOptions options = rung_options(portfolio.options(), k);
    SolveResult r = carried ? polish(rung, options, *carried, named) : ao_from_starts(rung, options, named);
    if (k == 0) {
      portfolio.offer(name, std::move(r));  // first: the result's history is this AO's own
      if (carried) portfolio.offer_plan("carried", *carried);
      break;
    }
    portfolio.note(r);
    if (r.success()) carried = raised(r.plan, kContinuationStepDb);
    else if (carried) carried = raised(*carried, kContinuationStepDb);
  }
}

// The ladder's rung below (plan_on_ladder): its best as it is (same rates), then polished by AO.
// Carried up, its powers are a step smaller and its rates the same; with the powers it had there
// every rate is higher (causality restored by scaling the relay down). In the flat high-SNR regime
// AO leaves the smaller powers as they are (the rate barely depends on them), so without the second
// start the relay's power shrank tenfold per rung, and the joint NLP crawled at 1e-6 of the budget.
void rung_below_member(const Mesh& m, const char* name) {
  Portfolio& portfolio = m.portfolio;
  portfolio.offer_plan(name, *m.rung_below);
  Plan as_planned = *m.rung_below_as_planned;
  scale_relay_power_to_feasible(m.scenario, as_planned);
  const std::string full = std::string(name) + " at its powers";
  portfolio.offer_plan(full, as_planned);
  const bool full_is_better = evaluate(m.scenario, as_planned).secrecy_rate_bits_per_hz >
                              evaluate(m.scenario, *m.rung_below).secrecy_rate_bits_per_hz;
  const std::string polished = std::string(name) + ", polished";
  if (!portfolio.stopped_before(polished))
    portfolio.offer(polished, polish(m.scenario, portfolio.options(), full_is_better ? as_planned : *m.rung_below,
                                     m.run.as_member(polished)));
}

// One joint NLP step from the portfolio's best (PlanSearch keeps the start if it is not better).
// On a ladder rung where the rate has gone flat (the rung's best gains less than
// kLadderFlatRelativeGain over the rung below's, carried up), the joint step is left out: there its
// trust regions met no gain and spent their whole 1500-iteration cap at each rung (config/paper.yaml,
// 2 s slots, 140 dB and up: 1.4-1.8 s a rung, the rate unchanged to 1e-6). At 130 dB (a gain of
// 2.8e-4 over 120 dB) it still runs: 0.04 s for +1.5e-5.
bool flat_rung(const Mesh& m) {
  if (!m.rung_below) return false;
  const double below = evaluate(m.scenario, *m.rung_below).guaranteed_secrecy_rate_bits_per_hz;
  return m.portfolio.best_rate() <= below + kLadderFlatRelativeGain * std::abs(below);
}

void joint_member(const Mesh& m, const char* name) {
  if (!m.portfolio.have()) return;
  if (flat_rung(m)) {
    m.portfolio.note_skipped(name, "flat");
    return;
  }
  PlanSearch search(m.scenario, m.portfolio.options(), m.run.as_member(name));
  search.start(m.portfolio.best().plan);
  search.step(Subproblem::kJoint, 1, 1);
  m.portfolio.offer(name, search.finish(SolveStatus::kConverged, "joint NLP from the best plan"));
}

// The exact improvements on the portfolio's best: silence the overheard relay slots, then re-solve
// the powers at that trajectory with those slots kept silent.
void exact_improvements_member(const Mesh& m, const char* /*name: each candidate has its own*/) {
  if (!m.portfolio.have()) return;
  const Scenario& scenario = m.scenario;
  const Plan base = m.portfolio.best().plan;
  m.portfolio.offer_plan("silenced", silence_overheard_relay(scenario, base));
  PowerMask mask;
  mask.relay_may_send = overheard_slots(scenario, base);
  mask.relay_may_send.flip();
  const PlannerOptions& o = m.portfolio.options();
  PlanSearch search(scenario, o, m.run.as_member("power re-solve"));
  search.set_power_mask(mask);
  search.start(m.portfolio.best().plan);
  const StepOutcome outcome = search.run_stage(Subproblem::kPower, 1, o.max_inner_iterations);
  m.portfolio.offer("power re-solve", search.finish(outcome, outcome == StepOutcome::kImproved, "masked power re-solve"));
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

SolveResult plan_on_ladder(const Scenario& scenario, const PlannerOptions& options, const RunContext& run,
                           const Plan* initial);

// Large N: the portfolio on the coarse mesh, interpolated, feasibility restored, polished by AO.
void mesh_member(const Mesh& m, const char* name) {
  const Scenario& scenario = m.scenario;
  Portfolio& portfolio = m.portfolio;
  const std::optional<Scenario> coarse = coarse_scenario(scenario);
  if (!coarse) return;
  const SolveResult coarse_best = plan_on_ladder(*coarse, portfolio.options(), m.run.as_member("coarse mesh"), nullptr);
  portfolio.note(coarse_best);
  if (!coarse_best.success()) return;
  Plan fine = interpolate_plan(*coarse, coarse_best.plan, scenario);
  if (evaluate(scenario, fine).violations.max() > 0.0) scale_relay_power_to_feasible(scenario, fine);
  portfolio.offer_plan("interpolated", fine);
  if (!portfolio.stopped_before(name)) portfolio.offer(name, polish(scenario, portfolio.options(), fine, m.run.as_member(name)));
}

bool always(const Mesh&) { return true; }
bool given_plan(const Mesh& m) { return m.initial != nullptr; }
// The baselines plan their own route: only when both endpoints are free is it the scenario's.
bool endpoints_free(const Mesh& m) { return !m.scenario.start && !m.scenario.end; }
bool above_mesh_slots(const Mesh& m) { return m.scenario.slots() > kMeshSlots; }
bool within_mesh_slots(const Mesh& m) { return m.scenario.slots() <= kMeshSlots; }
// Also when the members before it found nothing above the silent relay: a continuation whose lowest
// rung ended silent carries a silent plan up, and AO cannot leave zero power (paper_free, T = 20 s,
// a far zone, so one OMPL start: -3.9e-8 bps/Hz, where AO at the scenario's SNR finds 0.527).
bool ao_takes_part(const Mesh& m) {
  return above_mesh_slots(m) || !m.portfolio.have() || m.portfolio.best_rate() <= 0.0;
}
bool has_rung_below(const Mesh& m) { return m.rung_below != nullptr; }
// On the ladder only the lowest rung runs a continuation of its own: each rung above starts from
// the rung below's best, which is the continuation carried one step further.
bool continuation_takes_part(const Mesh& m) { return within_mesh_slots(m) && !has_rung_below(m); }

// One member of the portfolio: a named strategy, when it takes part, and what it runs.
struct PortfolioMember {
  const char* name;             // its name in the result's message and in the progress rows
  bool (*takes_part)(const Mesh&);
  void (*run)(const Mesh&, const char* name);
  bool after_stop = false;      // runs even once the run has stopped (costs nothing, or must run)
};

// Every member, in the order they run (a member may start from the best plan so far).
const std::vector<PortfolioMember>& portfolio_members() {
  static const std::vector<PortfolioMember> members = {
      // On the ladder's rungs above the lowest: the rung below's best (and its AO polish) first.
      {"rung below", &has_rung_below, &rung_below_member, true},
      // The continuation's lowest rung is AO from the usual starts (at a lower SNR, where AO's
      // local optima are better placed); AO from the same starts at the scenario's own SNR never
      // won on the paper configs and cost a quarter of the time (issue 21).
      {"continuation", &continuation_takes_part, &continuation_member},
      // AO runs on the fine mesh above kMeshSlots, on a run stopped before any plan was made (even
      // then it returns at least its starting plan), and after a continuation that ended silent.
      {"ao", &ao_takes_part, &ao_member, true},
      {"silent", &always, &silent_member, true},
      {"ao from the given plan", &given_plan, &given_plan_member},
      {"static", &endpoints_free, &static_member},
      {"ferry", &endpoints_free, &ferry_member},
      {"mesh", &above_mesh_slots, &mesh_member},
      {"joint", &within_mesh_slots, &joint_member},
      {"exact improvements", &always, &exact_improvements_member},
  };
  return members;
}

// The whole portfolio on `mesh.scenario`'s own slots (the coarse mesh first above kMeshSlots).
void portfolio_on_mesh(const Mesh& mesh) {
  for (const PortfolioMember& member : portfolio_members()) {
    if (!member.takes_part(mesh)) continue;
    if (!member.after_stop && mesh.portfolio.stopped_before(member.name)) continue;
    member.run(mesh, member.name);
  }
}

// The strongest link's SNR at the UAV's closest approach, with the larger budget sent at once. It
// moves dB for dB with ref_snr_db and with both budgets; the scene's geometry fixes the rest.
double peak_link_snr_db(const Scenario& s) {
  const double gap_m = std::max(1.0, s.altitude_m - std::max(s.alice.z(), s.bob.z()));
  return s.ref_snr_db + std::max(s.source_power_dbm, s.relay_power_dbm) - 30.0 - 20.0 * std::log10(gap_m);
}

// Rungs of the ladder below the scenario: every whole kLadderStepDb down to the floor
// (kLadderFloorPeakSnrDb; validate()'s lowest ref_snr_db too). Raising ref_snr_db or both budgets by
// whole steps only adds rungs at the top: the lower scenario's ladder is a part of the higher one's.
int ladder_rungs_below(const Scenario& s) {
  const double peak_db = peak_link_snr_db(s);
  int k = 0;
  while (s.ref_snr_db - (k + 1) * kLadderStepDb >= kMinRefSnrDb && peak_db - (k + 1) * kLadderStepDb >= kLadderFloorPeakSnrDb)
    ++k;
  return k;
}

// The ladder (issue 20, monotone at any SNR): the whole portfolio at each rung from the floor up,
// each rung also offered the rung below's best, carried up (every power scaled down by the step:
// the same rates, feasible). A rung computes exactly what plan_best() returns for that rung's
// scenario, so the result is never below plan_best() at any whole number of steps lower (down to
// the floor). Above kMeshSlots the ladder runs on the coarse mesh (mesh_member).
SolveResult plan_on_ladder(const Scenario& scenario, const PlannerOptions& options, const RunContext& run,
                           const Plan* initial) {
  Portfolio top(scenario, options, run);
  const int below = scenario.slots() <= kMeshSlots ? ladder_rungs_below(scenario) : 0;
  std::optional<Plan> below_best;  // the best of the rung below (its powers as planned there)
  std::optional<Plan> carried;     // the same as a plan of the rung at hand
  int k = below;
  for (; k > 0 && !run.should_stop(); --k) {
    const Scenario rung = lowered(scenario, k * kLadderStepDb);
    const std::string name = "rung " + format_number(rung.ref_snr_db) + " dB";
    Portfolio portfolio(rung, options, run);
    portfolio_on_mesh(Mesh{rung, portfolio, run.as_member(name), nullptr, carried ? &*carried : nullptr,
                           below_best ? &*below_best : nullptr});
    const SolveResult r = portfolio.finish();
    top.note_rung(name, r, portfolio.winner());
    if (r.success()) below_best = r.plan;
    else if (carried) below_best = *carried;
    if (below_best) carried = raised(*below_best, kLadderStepDb);
  }
  if (k > 0 && carried) carried = raised(*carried, k * kLadderStepDb);  // stopped below: carried to the top
  portfolio_on_mesh(Mesh{scenario, top, run, initial, carried ? &*carried : nullptr, below_best ? &*below_best : nullptr});
  return top.finish();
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
  return plan_best(scenario, options, RunContext(options, progress), initial);
}

SolveResult plan_best(const Scenario& scenario, const PlannerOptions& options, const RunContext& run,
                      const Plan* initial) {
  validate(scenario);
  validate(options);
  return plan_on_ladder(scenario, options, run, initial);
}

}  // namespace uav_relay_planner
