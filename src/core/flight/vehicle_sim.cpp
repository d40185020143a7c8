#include "uav_relay_planner/flight/vehicle_sim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/model/channel.h"
#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {

namespace {

void require(bool ok, const std::string& field, const std::string& rule, double value) {
  if (!ok) throw InputError(field, rule + " (got " + format_number(value) + ")");
}

// |v| clipped to limit, direction kept.
Vec2 clip_norm(const Vec2& v, double limit) {
  const double n = v.norm();
  return n > limit ? Vec2(v * (limit / n)) : v;
}

// Squared distance from a UAV at p (actual height) to a ground node.
double distance_sq_m2(const Vec3& p, const Vec3& node) { return (p - node).squaredNorm(); }

}  // namespace

void validate(const TrackingParams& t) {
  require(std::isfinite(t.bandwidth_radps) && t.bandwidth_radps > 0.0, "tracking.bandwidth_radps", "must be > 0",
          t.bandwidth_radps);
  require(std::isfinite(t.damping) && t.damping > 0.0, "tracking.damping", "must be > 0", t.damping);
  require(std::isfinite(t.default_max_accel_mps2) && t.default_max_accel_mps2 > 0.0,
          "tracking.default_max_accel_mps2", "must be > 0", t.default_max_accel_mps2);
  require(std::isfinite(t.drag_per_s) && t.drag_per_s >= 0.0, "tracking.drag_per_s", "must be >= 0", t.drag_per_s);
  require(std::isfinite(t.step_hz) && t.step_hz > 0.0 && t.step_hz <= 1e5, "tracking.step_hz", "must be in (0, 1e5]",
          t.step_hz);
}

void validate(const WindParams& w) {
  require(w.mean_mps.allFinite(), "wind.mean_mps", "must be finite", w.mean_mps.norm());
  require(std::isfinite(w.gust_mps) && w.gust_mps >= 0.0, "wind.gust_mps", "must be >= 0", w.gust_mps);
  require(std::isfinite(w.gust_tau_s) && w.gust_tau_s > 0.0, "wind.gust_tau_s", "must be > 0", w.gust_tau_s);
  require(std::isfinite(w.position_noise_m) && w.position_noise_m >= 0.0, "wind.position_noise_m", "must be >= 0",
          w.position_noise_m);
}

// ---------------------------------------------------------------------------------------------
// VehicleSim
// ---------------------------------------------------------------------------------------------

VehicleSim::VehicleSim(const Scenario& scenario, const FlightReference& reference, const TrackingParams& tracking,
                       const WindParams& wind, double reference_start_s)
    : reference_(reference),
      reference_start_s_(reference_start_s),
      tracking_(tracking),
      wind_(wind),
      max_accel_mps2_(scenario.max_accel_mps2 ? *scenario.max_accel_mps2 : tracking.default_max_accel_mps2),
      max_speed_mps_(scenario.max_speed_mps) {
  validate(tracking_);
  validate(wind_);
  // Two streams, so switching the noise on does not change the gusts of a seed.
  std::seed_seq gust_seed{wind_.seed, 0x67757374u};
  std::seed_seq noise_seed{wind_.seed, 0x6e6f6973u};
  gust_rng_.seed(gust_seed);
  noise_rng_.seed(noise_seed);
  // The gusts start from their stationary distribution: a flight does not begin in still air.
  std::normal_distribution<double> normal(0.0, 1.0);
  if (wind_.gust_mps > 0.0) gust_mps_ = Vec2(normal(gust_rng_), normal(gust_rng_)) * wind_.gust_mps;
  reset_on_reference(reference_start_s_);
}

void VehicleSim::reset(double t_s, const Vec3& position_m, const Vec3& velocity_mps) {
  state_ = VehicleState{};
  state_.t_s = t_s;
  state_.position_m = position_m;
  state_.velocity_mps = velocity_mps;
  state_.wind_mps = wind_.mean_mps + gust_mps_;
  state_.tracking_error_m = (position_m - reference_.position(t_s - reference_start_s_)).norm();
}

void VehicleSim::reset_on_reference(double t_s) {
  const double tr = t_s - reference_start_s_;
  reset(t_s, reference_.position(tr), reference_.velocity(tr));
}

void VehicleSim::set_reference(const FlightReference& reference, double reference_start_s) {
  reference_ = reference;
  reference_start_s_ = reference_start_s;
  state_.tracking_error_m = (state_.position_m - reference_.position(state_.t_s - reference_start_s_)).norm();
}

const VehicleState& VehicleSim::step(double dt_s, double t_mission_s) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) throw InputError("step", "dt_s must be > 0 (got " + format_number(dt_s) + ")");
  if (!std::isfinite(t_mission_s)) throw InputError("step", "t_mission_s must be finite");
  state_.t_s = t_mission_s;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s * tracking_.step_hz - 1e-9)));
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) substep(h);
  state_.t_s = t_mission_s + dt_s;  // no drift from summing h
  return state_;
}

void VehicleSim::substep(double h) {
  const double tr = state_.t_s - reference_start_s_;
  const Vec3 p_ref = reference_.position(tr);
  const Vec3 v_ref = reference_.velocity(tr);
  const Vec3 a_ref = reference_.accel(tr);

  Vec2 p_meas = state_.position_m.head<2>();
  if (wind_.position_noise_m > 0.0) {
    std::normal_distribution<double> normal(0.0, wind_.position_noise_m);
    p_meas += Vec2(normal(noise_rng_), normal(noise_rng_));
  }
  const Vec2 v = state_.velocity_mps.head<2>();
  const Vec2 demand = a_ref.head<2>() + tracking_.kp() * (p_ref.head<2>() - p_meas) + tracking_.kd() * (v_ref.head<2>() - v);
  const Vec2 command = clip_norm(demand, max_accel_mps2_);

  // Wind over this step; the net acceleration is the command plus the drag the autopilot cannot
  // see: -c (v - w) + c v = c w.
  const Vec2 wind = wind_.mean_mps + gust_mps_;
  const Vec2 accel = command + tracking_.drag_per_s * wind;

  Vec2 p = state_.position_m.head<2>() + v * h + 0.5 * accel * h * h;
  const Vec2 v_next = clip_norm(v + accel * h, max_speed_mps_);

  // Gauss-Markov gust: exact discretisation of dg = -g / tau dt + sigma sqrt(2 / tau) dW.
  if (wind_.gust_mps > 0.0) {
    const double phi = std::exp(-h / wind_.gust_tau_s);
    const double kick = wind_.gust_mps * std::sqrt(std::max(0.0, 1.0 - phi * phi));
    std::normal_distribution<double> normal(0.0, 1.0);
    gust_mps_ = phi * gust_mps_ + kick * Vec2(normal(gust_rng_), normal(gust_rng_));
  }

  state_.t_s += h;
  const double tn = state_.t_s - reference_start_s_;
  const Vec3 p_ref_next = reference_.position(tn);
  state_.position_m = Vec3(p.x(), p.y(), p_ref_next.z());
  state_.velocity_mps = Vec3(v_next.x(), v_next.y(), reference_.velocity(tn).z());
  state_.wind_mps = wind;
  state_.commanded_accel_mps2 = command;
  state_.demanded_accel_mps2 = demand.norm();
  state_.tracking_error_m = (state_.position_m - p_ref_next).norm();
}

// ---------------------------------------------------------------------------------------------
// Causality chains
// ---------------------------------------------------------------------------------------------

RealizedInformation causal_information(const Scenario& scenario, const std::vector<double>& rate_relay,
                                       const std::vector<double>& rate_bob,
                                       const std::vector<std::vector<double>>& rate_eve_each) {
  const size_t slots = rate_relay.size();
  const size_t eves = rate_eve_each.size();
  RealizedInformation r;
  r.rate_relay = rate_relay;
  r.rate_bob = rate_bob;
  r.rate_eve_each = rate_eve_each;
  r.delivered_bob.assign(slots, 0.0);
  r.learnt_eve.assign(eves, std::vector<double>(slots, 0.0));
  r.relay_buffer.assign(slots, 0.0);

  // The chains of model/initial_state.h: what the relay holds for Bob (its buffer), and what it
  // has received in all, of which eve k has heard eve_known[k].
  double buffer = 0.0, received = 0.0;
  std::vector<double> eve_known(eves, 0.0);
  if (scenario.initial_state) {
    buffer = scenario.initial_state->relay_buffer_bits_per_hz;
    received = scenario.initial_state->relay_received_bits_per_hz;
    for (size_t k = 0; k < eves && k < scenario.initial_state->eve_information_bits_per_hz.size(); ++k)
      eve_known[k] = scenario.initial_state->eve_information_bits_per_hz[k];
  }
  const size_t first = static_cast<size_t>(scenario.first_relay_slot());
  for (size_t n = 0; n < slots; ++n) {
    // The relay sends in slot n only what it received before slot n (decode-and-forward).
    if (n >= first) {
      const double sent = std::min(std::max(0.0, rate_bob[n]), std::max(0.0, buffer));
      r.delivered_bob[n] = sent;
      buffer -= sent;
      r.shortfall_total += std::max(0.0, rate_bob[n]) - sent;
      for (size_t k = 0; k < eves; ++k) {
        const double heard = std::min(std::max(0.0, rate_eve_each[k][n]), std::max(0.0, received - eve_known[k]));
        r.learnt_eve[k][n] = heard;
        eve_known[k] += heard;
      }
    }
    const double in = std::max(0.0, rate_relay[n]);
    buffer += in;
    received += in;
    r.received_total += in;
    r.relay_buffer[n] = buffer;
    r.delivered_total += r.delivered_bob[n];
    double worst_eve = 0.0;
    for (size_t k = 0; k < eves; ++k) worst_eve = std::max(worst_eve, r.learnt_eve[k][n]);
    // Per slot, as evaluate() sums the secrecy rate (Bob's minus the strongest eve's).
    r.secrecy_rate_sum += r.delivered_bob[n] - worst_eve;
  }
  r.secrecy_bits_per_hz = r.secrecy_rate_sum * scenario.slot_s;
  return r;
}

// ---------------------------------------------------------------------------------------------
// RealizedLinks
// ---------------------------------------------------------------------------------------------

RealizedLinks::RealizedLinks(const Scenario& scenario, const Plan& plan, const FlightReference& reference,
                             double reference_start_s)
    : scenario_(&scenario),
      source_power_w_(plan.source_power_w),
      relay_power_w_(plan.relay_power_w),
      first_window_s_(reference.slot_window_start_s(0) + reference_start_s),
      slot_s_(scenario.slot_s),
      relay_integral_(plan.slots(), 0.0),
      bob_integral_(plan.slots(), 0.0),
      eve_integral_(scenario.eves.size(), std::vector<double>(plan.slots(), 0.0)) {}

RealizedLinks::Rates RealizedLinks::rates_at(int n, const Vec3& p) const {
  const Scenario& s = *scenario_;
  const double g0 = s.ref_snr();
  const double ps = std::max(0.0, source_power_w_[n]);
  const double pr = std::max(0.0, relay_power_w_[n]);
  Rates r;
  r.relay = link_rate(ps, g0, distance_sq_m2(p, s.alice));
  r.bob = link_rate(pr, g0, distance_sq_m2(p, s.bob));
  r.eve.reserve(s.eves.size());
  for (const Vec3& e : s.eves) r.eve.push_back(link_rate(pr, g0, distance_sq_m2(p, e)));
  return r;
}

void RealizedLinks::add(double t0_s, const Vec3& p0_m, double t1_s, const Vec3& p1_m) {
  if (!(t1_s > t0_s)) return;
  const int slots = static_cast<int>(relay_integral_.size());
  auto at = [&](double t) -> Vec3 { return p0_m + (p1_m - p0_m) * ((t - t0_s) / (t1_s - t0_s)); };
  // The windows the interval overlaps; each piece is a trapezoid with that window's powers.
  const int n_lo = std::max(0, static_cast<int>(std::floor((t0_s - first_window_s_) / slot_s_)));
  const int n_hi = std::min(slots - 1, static_cast<int>(std::floor((t1_s - first_window_s_) / slot_s_)));
  for (int n = n_lo; n <= n_hi; ++n) {
    const double w0 = first_window_s_ + n * slot_s_;
    const double a = std::max(t0_s, w0), b = std::min(t1_s, w0 + slot_s_);
    if (!(b > a)) continue;
    const Rates ra = rates_at(n, at(a)), rb = rates_at(n, at(b));
    const double half = 0.5 * (b - a);
    relay_integral_[n] += half * (ra.relay + rb.relay);
    bob_integral_[n] += half * (ra.bob + rb.bob);
    for (size_t k = 0; k < eve_integral_.size(); ++k) eve_integral_[k][n] += half * (ra.eve[k] + rb.eve[k]);
  }
}

RealizedInformation RealizedLinks::result() const {
  const size_t slots = relay_integral_.size();
  std::vector<double> relay(slots), bob(slots);
  std::vector<std::vector<double>> eve(eve_integral_.size(), std::vector<double>(slots));
  for (size_t n = 0; n < slots; ++n) {
    relay[n] = relay_integral_[n] / slot_s_;
    bob[n] = bob_integral_[n] / slot_s_;
    for (size_t k = 0; k < eve.size(); ++k) eve[k][n] = eve_integral_[k][n] / slot_s_;
  }
  return causal_information(*scenario_, relay, bob, eve);
}

// ---------------------------------------------------------------------------------------------
// fly
// ---------------------------------------------------------------------------------------------

double propulsion_power_w(const Scenario& scenario, const VehicleState& state) {
  return scenario.vehicle.propulsion.power_w((state.velocity_mps.head<2>() - state.wind_mps).norm());
}

FlightRecorder::FlightRecorder(const Scenario& scenario, FlightResult& result, const VehicleState& first)
    : scenario_(&scenario), result_(&result), power_w_(propulsion_power_w(scenario, first)) {
  record(first);
}

void FlightRecorder::record(const VehicleState& s) {
  FlightSample f;
  f.t_s = s.t_s;
  f.position_m = s.position_m;
  f.velocity_mps = s.velocity_mps;
  f.tracking_error_m = s.tracking_error_m;
  f.commanded_accel_mps2 = s.commanded_accel_mps2;
  result_->samples.push_back(f);
}

void FlightRecorder::step(const VehicleState& s, double h_s) {
  const double power_w = propulsion_power_w(*scenario_, s);
  result_->energy_used_j += 0.5 * (power_w_ + power_w) * h_s;  // trapezoid
  power_w_ = power_w;
  record(s);
  result_->worst_commanded_accel_mps2 = std::max(result_->worst_commanded_accel_mps2, s.commanded_accel_mps2.norm());
  result_->worst_demanded_accel_mps2 = std::max(result_->worst_demanded_accel_mps2, s.demanded_accel_mps2);
  ++steps_;
  if (s.demanded_accel_mps2 > result_->accel_limit_mps2) ++saturated_;
}

void FlightRecorder::finish() {
  FlightResult& r = *result_;
  r.saturated_fraction = steps_ > 0 ? static_cast<double>(saturated_) / steps_ : 0.0;
  double sum = 0.0;
  for (const FlightSample& f : r.samples) {
    r.max_tracking_error_m = std::max(r.max_tracking_error_m, f.tracking_error_m);
    sum += f.tracking_error_m;
  }
  r.mean_tracking_error_m = sum / r.samples.size();
}

void FlightRecorder::realize(const RealizedInformation& realized) {
  FlightResult& r = *result_;
  r.realized = realized;
  r.realized_secrecy_bits_per_hz = realized.secrecy_bits_per_hz;
  r.realized_ratio = r.planned_secrecy_bits_per_hz != 0.0 ? r.realized_secrecy_bits_per_hz / r.planned_secrecy_bits_per_hz : 1.0;
}

void apply_upset(const FlightOptions& options, double t0_s, double h_s, VehicleSim& sim) {
  if (!(options.upset_at_s >= t0_s && options.upset_at_s < t0_s + h_s)) return;
  const VehicleState v = sim.state();
  sim.reset(v.t_s, v.position_m + Vec3(options.upset_m.x(), options.upset_m.y(), 0.0), v.velocity_mps);
}

FlightResult fly(const Scenario& scenario, const Plan& plan, const FlightOptions& options) {
  validate(options.tracking);
  validate(options.wind);
  if (!options.start_offset_m.allFinite()) throw InputError("start_offset_m", "must be finite");
  if (!std::isfinite(options.upset_at_s) || !options.upset_m.allFinite()) throw InputError("upset", "must be finite");
  const Evaluation planned = evaluate(scenario, plan);  // InputError on a plan of another shape
  const FlightReference reference(scenario, plan);

  FlightResult result;
  result.planned_secrecy_bits_per_hz = planned.secrecy_rate_bits_per_hz * scenario.slot_s;
  result.planned_energy_j = planned.propulsion_energy_j;

  // A whole number of steps per slot, so every step lies in one slot window.
  const int per_slot = std::max(1, static_cast<int>(std::ceil(scenario.slot_s * options.tracking.step_hz - 1e-9)));
  const double h = scenario.slot_s / per_slot;
  const int steps = static_cast<int>(std::ceil(reference.duration_s() / h - 1e-9));
  result.step_s = h;

  VehicleSim sim(scenario, reference, options.tracking, options.wind);
  result.accel_limit_mps2 = sim.max_accel_mps2();
  const Vec3 offset(options.start_offset_m.x(), options.start_offset_m.y(), 0.0);
  sim.reset(0.0, reference.position(0.0) + offset, reference.velocity(0.0));
  RealizedLinks links(scenario, plan, reference);

  result.samples.reserve(steps + 1);
  FlightRecorder recorder(scenario, result, sim.state());
  for (int i = 0; i < steps; ++i) {
    const double t0 = i * h;
    const Vec3 p0 = sim.state().position_m;
    sim.step(h, t0);
    apply_upset(options, t0, h, sim);
    links.add(t0, p0, (i + 1) * h, sim.state().position_m);
    recorder.step(sim.state(), h);
  }
  recorder.finish();
  recorder.realize(links.result());
  return result;
}

std::string format_flown_csv(const std::vector<FlightSample>& samples) {
  std::string out = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,tracking_error_m\n";
  out.reserve(out.size() + samples.size() * 120);
  char buf[256];
  for (const FlightSample& f : samples) {
    std::snprintf(buf, sizeof(buf), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", f.t_s, f.position_m.x(),
                  f.position_m.y(), f.position_m.z(), f.velocity_mps.x(), f.velocity_mps.y(), f.tracking_error_m);
    out += buf;
  }
  return out;
}

}  // namespace uav_relay_planner
