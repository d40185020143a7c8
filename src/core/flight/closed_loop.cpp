// The closed loop flown in the core (closed_loop.h).
#include "uav_relay_planner/flight/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/flight/resume.h"
#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {

void validate(const ClosedLoopOptions& o) {
  auto require = [](const char* field, double v, bool ok, const char* rule) {
    if (!ok) throw InputError(std::string("closed_loop.") + field + ": must be a finite number " + rule + " (got " + format_number(v) + ")");
  };
  require("tracking_error_m", o.tracking_error_m, std::isfinite(o.tracking_error_m) && o.tracking_error_m >= 0.0, ">= 0 (0 = off)");
  require("shortfall_bits_per_hz", o.shortfall_bits_per_hz,
          std::isfinite(o.shortfall_bits_per_hz) && o.shortfall_bits_per_hz >= 0.0, ">= 0 (0 = off)");
  require("lead_time_s", o.lead_time_s, std::isfinite(o.lead_time_s) && o.lead_time_s >= 0.0, ">= 0");
  require("holdoff_s", o.holdoff_s, std::isfinite(o.holdoff_s) && o.holdoff_s >= 0.0, ">= 0");
  require_plans_from_start(o.mode, "closed_loop.mode", "plan a segment");
  validate(o.planner);
}

namespace {

// The plan being flown: its scenario, reference, the mission time its clock starts at, and the
// realized information since then.
struct Running {
  Scenario scenario;
  Plan plan;
  FlightReference reference;
  double start_s = 0.0;
  std::unique_ptr<RealizedLinks> links;

  Running(Scenario s, Plan p, double start) : scenario(std::move(s)), plan(std::move(p)), reference(scenario, plan), start_s(start) {
    links = std::make_unique<RealizedLinks>(scenario, plan, reference, start_s);
  }
  double end_s() const { return start_s + reference.duration_s(); }
};

// Sums of the plans flown before the running one.
struct Flown {
  double received = 0.0, delivered = 0.0, shortfall = 0.0, secrecy_rate_sum = 0.0;
  void add(const RealizedInformation& r) {
    received += r.received_total;
    delivered += r.delivered_total;
    shortfall += r.shortfall_total;
    secrecy_rate_sum += r.secrecy_rate_sum;
  }
};

constexpr double kTriggerCheck_s = 0.1;  // how often the trigger looks at the chains

}  // namespace

ClosedLoopFlight fly_closed_loop(const Scenario& scenario, const Plan& plan, const FlightOptions& options,
                                 const ClosedLoopOptions& loop) {
  validate(options.tracking);
  validate(options.wind);
  validate(loop);
  if (!options.start_offset_m.allFinite()) throw InputError("start_offset_m", "must be finite");
  if (!std::isfinite(options.upset_at_s) || !options.upset_m.allFinite()) throw InputError("upset", "must be finite");
  const Evaluation planned = evaluate(scenario, plan);  // InputError on a plan of another shape

  ClosedLoopFlight out;
  FlightResult& result = out.flight;
  result.planned_secrecy_bits_per_hz = planned.secrecy_rate_bits_per_hz * scenario.slot_s;
  result.planned_energy_j = planned.propulsion_energy_j;

  auto running = std::make_unique<Running>(scenario, plan, 0.0);
  std::unique_ptr<Running> pending;
  const int per_slot = std::max(1, static_cast<int>(std::ceil(scenario.slot_s * options.tracking.step_hz - 1e-9)));
  const double h = scenario.slot_s / per_slot;
  result.step_s = h;

  VehicleSim sim(scenario, running->reference, options.tracking, options.wind);
  result.accel_limit_mps2 = sim.max_accel_mps2();
  const Vec3 offset(options.start_offset_m.x(), options.start_offset_m.y(), 0.0);
  sim.reset(0.0, running->reference.position(0.0) + offset, running->reference.velocity(0.0));

  FlightRecorder recorder(scenario, result, sim.state());
  Flown before;
  double holdoff_until_s = loop.holdoff_s, next_check_s = 0.0;

  for (long i = 0;; ++i) {
    const double t0 = i * h;
    if (t0 >= running->end_s() - 1e-9) break;
    if (pending && t0 >= pending->start_s - 1e-9) {  // the segment takes over
      before.add(running->links->result());
      running = std::move(pending);
      sim.set_reference(running->reference, running->start_s);
      holdoff_until_s = t0 + loop.holdoff_s;
      ++out.segments_flown;
    }
    const Vec3 p0 = sim.state().position_m;
    sim.step(h, t0);
    apply_upset(options, t0, h, sim);
    const VehicleState& s = sim.state();
    running->links->add(t0, p0, t0 + h, s.position_m);
    recorder.step(s, h);

    const double t1 = t0 + h;
    if (pending || t1 < holdoff_until_s || t1 < next_check_s) continue;
    next_check_s = t1 + kTriggerCheck_s;
    const RealizedInformation so_far = running->links->result();
    const double shortfall = so_far.shortfall_total * scenario.slot_s;
    ClosedLoopEvent ev;
    if (loop.tracking_error_m > 0.0 && s.tracking_error_m > loop.tracking_error_m)
      ev.reason = "tracking error " + format_number(s.tracking_error_m, 4) + " m";
    else if (loop.shortfall_bits_per_hz > 0.0 && shortfall > loop.shortfall_bits_per_hz)
      ev.reason = "Bob's shortfall " + format_number(shortfall, 4) + " bits/Hz";
    if (ev.reason.empty()) continue;
    ev.t_s = t1;
    holdoff_until_s = t1 + loop.holdoff_s;  // once per holdoff, published or not
    try {
      const double local_s = t1 - running->start_s;
      const int kept = slots_over_at(running->scenario, running->reference, local_s + loop.lead_time_s, "lead_time_s");
      const VehicleFix fix = predict_fix(running->scenario, running->plan, running->reference, kept, local_s,
                                         s.position_m.head<2>(), s.velocity_mps.head<2>(), information_so_far(so_far));
      const ResumeResult r = resume_from_vehicle(running->scenario, running->plan, kept, fix, loop.planner, loop.mode);
      ev.segment_start_s = running->start_s + segment_start_s(running->reference, kept);
      ev.first_slot = r.kept_slots + 1;
      ev.message = r.plan.message;
      ev.published = r.worth_switching();
      ev.segment_secrecy_bits_per_hz = r.segment_secrecy_bits_per_hz;
      ev.keep_secrecy_bits_per_hz = r.keep_secrecy_bits_per_hz;
      if (ev.published) {
        pending = std::make_unique<Running>(r.segment, r.plan.plan, ev.segment_start_s);
      }
    } catch (const InputError& e) {
      ev.message = e.what();  // too late in the mission, or the vehicle's state cannot be planned from
    }
    out.events.push_back(ev);
  }
  recorder.finish();
  // The realized information of every plan flown, summed (per-slot vectors: the last plan's).
  RealizedInformation realized = running->links->result();
  before.add(realized);
  realized.received_total = before.received;
  realized.delivered_total = before.delivered;
  realized.shortfall_total = before.shortfall;
  realized.secrecy_rate_sum = before.secrecy_rate_sum;
  realized.secrecy_bits_per_hz = before.secrecy_rate_sum * scenario.slot_s;
  recorder.realize(realized);
  return out;
}

}  // namespace uav_relay_planner
