// A mission segment from the vehicle's actual state (resume.h).
#include "uav_relay_planner/flight/resume.h"

#include <algorithm>
#include <cmath>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/search/run_context.h"

namespace uav_relay_planner {

namespace {
constexpr int kPlannedSamplesPerSlot = 20;  // trapezoid steps per slot along the reference
}  // namespace

InformationSoFar information_so_far(const RealizedInformation& realized) {
  InformationSoFar so_far;
  so_far.received = realized.received_total;
  so_far.delivered = realized.delivered_total;
  for (const std::vector<double>& learnt : realized.learnt_eve) {
    double sum = 0.0;
    for (double x : learnt) sum += x;
    so_far.eve.push_back(sum);
  }
  return so_far;
}

InformationSoFar planned_information_at(const Scenario& mission, const Plan& plan, const FlightReference& reference,
                                        double t_s) {
  // A vehicle exactly on the reference, integrated as RealizedLinks integrates a real one, so a
  // vehicle on its reference differs from it by nothing but the integration.
  RealizedLinks links(mission, plan, reference);
  const double h = mission.slot_s / kPlannedSamplesPerSlot;
  for (double t = 0.0; t < t_s - 1e-12; t += h) {
    const double t1 = std::min(t + h, t_s);
    links.add(t, reference.position(t), t1, reference.position(t1));
  }
  return information_so_far(links.result());
}

int slots_over_at(const Scenario& mission, const FlightReference& reference, double splice_s, const std::string& field) {
  if (!std::isfinite(splice_s)) throw InputError(field, "must be a finite number of seconds (got " + format_number(splice_s) + ")");
  const int slots = mission.slots();
  const double first_s = reference.slot_window_start_s(0);
  const double kept = std::ceil((splice_s - first_s) / mission.slot_s - 1e-9);
  if (kept < 1.0 || kept > slots - 3) {
    throw InputError(field, "a segment must start after at least one slot and leave at least two, i.e. lie in [" +
                     format_number(first_s) + ", " + format_number(reference.slot_window_start_s(slots - 3)) +
                     "] s on the flight clock for N = " + std::to_string(slots) + " slots of " +
                     format_number(mission.slot_s) + " s (got " + format_number(splice_s) + ")");
  }
  return static_cast<int>(kept);
}

double segment_start_s(const FlightReference& reference, int kept) { return reference.slot_window_start_s(kept); }

InitialState carried_state(const Scenario& mission, const Plan& plan, int kept, const VehicleFix& fix) {
  InitialState st = state_after(mission, plan, kept);
  st.elapsed_s += mission.slot_s;  // the fix's move: slot kept's window, nothing sent
  {  // ... flown at about the old plan's move into slot kept
    const Evaluation ev = evaluate(mission, plan);
    const std::size_t move = mission.start ? kept : kept - 1;
    if (move < ev.move_power_w.size() && std::isfinite(ev.move_power_w[move]))
      st.propulsion_energy_j += ev.move_power_w[move] * mission.slot_s;
  }
  st.velocity_mps = fix.velocity_mps;
  st.flown_velocity_mps.reset();
  if (fix.realized && fix.planned) {
    const InformationSoFar& r = *fix.realized;
    const InformationSoFar& p = *fix.planned;
    if (r.eve.size() != mission.eves.size() || p.eve.size() != mission.eves.size())
      throw InputError("fix", "realized and planned information need one entry per eve (" +
                       std::to_string(mission.eves.size()) + ")");
    const double received = std::max(0.0, st.relay_received_bits_per_hz + (r.received - p.received));
    const double delivered_shift = r.delivered - p.delivered;
    st.relay_buffer_bits_per_hz =
        std::clamp(st.relay_buffer_bits_per_hz + (r.received - p.received) - delivered_shift, 0.0, received);
    st.relay_received_bits_per_hz = received;
    for (size_t k = 0; k < mission.eves.size(); ++k)
      st.eve_information_bits_per_hz[k] =
          std::clamp(st.eve_information_bits_per_hz[k] + (r.eve[k] - p.eve[k]), 0.0, received);
  }
  return st;
}

VehicleFix predict_fix(const Scenario& mission, const Plan& plan, const FlightReference& reference, int kept,
                       double t_now_s, const Vec2& position_now_m, const Vec2& velocity_now_mps,
                       const InformationSoFar& realized_now) {
  const double at_s = segment_start_s(reference, kept);
  const double lead_s = std::max(0.0, at_s - t_now_s);
  const Vec2 error_m = position_now_m - reference.position(t_now_s).head<2>();
  const Vec2 error_rate_mps = velocity_now_mps - reference.velocity(t_now_s).head<2>();
  VehicleFix fix;
  fix.position_m = reference.position(at_s).head<2>() + error_m + error_rate_mps * lead_s;
  fix.velocity_mps = reference.velocity(at_s).head<2>() + error_rate_mps;
  if (fix.velocity_mps.norm() > mission.max_speed_mps) fix.velocity_mps *= mission.max_speed_mps / fix.velocity_mps.norm();
  fix.realized = realized_now;
  fix.planned = planned_information_at(mission, plan, reference, t_now_s);
  return fix;
}

namespace {

// What an initial_state field of a segment is made of, for messages about the vehicle rather than
// about keys the user never wrote.
std::string segment_source(const std::string& field) {
  if (field == "velocity_mps") return "the vehicle's velocity";
  if (field == "flown_velocity_mps") return "the old plan's last kept move";
  if (field == "source_energy_j" || field == "relay_energy_j") return "the old plan's kept slots' transmit energy";
  if (field == "propulsion_energy_j") return "the old plan's kept moves";
  if (field == "elapsed_s") return "the segment's start time";
  return "the information realized so far (relay_state.plan_realized_*)";
}

}  // namespace

Scenario segment_scenario(const Scenario& mission, const Plan& plan, int kept, const VehicleFix& fix) {
  if (!fix.position_m.allFinite() || !fix.velocity_mps.allFinite())
    throw InputError("fix", "the vehicle's position and velocity must be finite");
  Scenario segment = mission;
  segment.initial_state = carried_state(mission, plan, kept, fix);
  segment.horizon_s = (mission.slots() - kept - 1) * mission.slot_s;
  segment.start = fix.start_m(mission.slot_s);
  segment.vehicle.start_altitude_m.reset();  // at altitude: the climb, if any, is over
  try {
    validate(segment);
  } catch (const InputError& e) {
    const std::string at = "the vehicle's state at the splice";
    if (e.field() == "start") throw InputError(at, "the vehicle's position " + e.rule());
    const std::string prefix = "initial_state.";
    if (!e.about("initial_state")) throw e.from(at);
    std::string field = e.field().substr(std::min(prefix.size(), e.field().size()));
    field = field.substr(0, field.find('['));
    throw InputError(at, segment_source(field) + ": " + e.rule() + " (carried state " + e.field() + ")");
  }
  return segment;
}

namespace {

// Keeping the old plan (ResumeResult): its slots kept .. N-1, the one the segment's first move
// spends silent included, flown at the vehicle's offset, which shrinks each slot by the room the
// plan's speed leaves under max_speed_mps; guaranteed secrecy [bits/Hz].
double keep_secrecy_bits_per_hz(const Scenario& mission, const Plan& old_plan, int kept, const VehicleFix& fix) {
  const FlightReference reference(mission, old_plan);
  Vec2 offset_m = fix.position_m - reference.position(segment_start_s(reference, kept)).head<2>();
  Plan flown = old_plan;
  for (int n = kept; n < flown.slots(); ++n) {
    const double move_m = (old_plan.position(n) - old_plan.position(n - 1)).norm();
    const double room_m = std::max(0.0, mission.step_m() - move_m);
    const double left_m = offset_m.norm();
    offset_m *= left_m > room_m ? (left_m - room_m) / left_m : 0.0;
    flown.x_m[n] += offset_m.x();
    flown.y_m[n] += offset_m.y();
  }
  const Evaluation ev = evaluate(mission, flown);
  double sum = 0.0;
  for (int n = kept; n < flown.slots(); ++n) {
    double eve = 0.0;
    for (const std::vector<double>& e : ev.rate_eve_guaranteed_each) eve = std::max(eve, e[n]);
    sum += ev.rate_bob[n] - eve;
  }
  return sum * mission.slot_s;
}

// Ranked by the guaranteed rate, as replan() ranks.
bool better(const SolveResult& a, const SolveResult& b) {
  return a.success() && (!b.success() || a.evaluation.guaranteed_secrecy_rate_bits_per_hz >
                                             b.evaluation.guaranteed_secrecy_rate_bits_per_hz);
}

}  // namespace

ResumeResult resume_from_vehicle(const Scenario& mission, const Plan& old_plan, int kept, const VehicleFix& fix,
                                 const PlannerOptions& options, PlanMode mode, const ProgressCallback& progress) {
  validate(mission);
  require_plans_from_start(mode, "mode", "resume a mission");
  validate(mission, old_plan);
  // One run: options.time_limit_s covers both candidates, and a cancel stops them both.
  const RunContext run(options, progress);
  ResumeResult out;
  out.segment = segment_scenario(mission, old_plan, kept, fix);
  out.kept_slots = kept + 1;
  const Plan old_rest = slice(old_plan, kept + 1, out.segment.slots());

  out.plan = plan_relay_from(out.segment, options, mode, old_rest, run);
  out.chosen = "warm";
  std::string warm_note;
  if (mode != PlanMode::kBest && out.plan.status != SolveStatus::kCancelled && !run.should_stop()) {
    SolveResult fresh = plan_relay(out.segment, options, mode, run);
    warm_note = "; warm from the old slots: " + to_string(out.plan.status) +
                (out.plan.success() ? ", " + format_number(out.plan.evaluation.secrecy_rate_bits_per_hz * mission.slot_s, 6) + " bits/Hz" : "");
    if (better(fresh, out.plan) || !out.plan.success()) {
      out.plan = std::move(fresh);
      out.chosen = "fresh";
    }
  }
  out.plan.message = "segment from the vehicle at slot " + std::to_string(kept + 2) + " (" + out.chosen +
                     "): " + out.plan.message + (out.chosen == "fresh" ? warm_note : "");
  out.keep_secrecy_bits_per_hz = keep_secrecy_bits_per_hz(mission, old_plan, kept, fix);
  out.segment_secrecy_bits_per_hz = out.plan.evaluation.guaranteed_secrecy_rate_bits_per_hz * mission.slot_s;
  if (out.plan.success() && !out.worth_switching())
    out.plan.message += "; keeping the old plan promises " + format_number(out.keep_secrecy_bits_per_hz, 6) +
                        " bits/Hz >= the segment's " + format_number(out.segment_secrecy_bits_per_hz, 6);
  out.plan.solve_time_s = run.elapsed_s();
  return out;
}

}  // namespace uav_relay_planner
