// Scenario helpers and validation (scenario.h).
#include "uav_relay_planner/model/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/limits.h"

namespace uav_relay_planner {
namespace {

std::string num(double v) { return format_number(v); }

std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }
std::string vec(const Vec2& v) { return "[" + num(v.x()) + ", " + num(v.y()) + "]"; }

[[noreturn]] void fail(const std::string& field, const std::string& rule) {
  throw InputError(field, rule);
}

void require_positive(const std::string& field, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(field, "must be a finite number > 0 (got " + num(v) + ")");
}

void require_range(const std::string& field, double v, double lo, double hi, const std::string& unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    fail(field, "must be a finite number in [" + num(lo) + ", " + num(hi) + "] " + unit + " (got " +
                    num(v) + ")");
  }
}

// Finite and within the documented coordinate range (limits.h).
template <typename V>
void require_coordinates(const std::string& field, const V& v) {
  if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
    fail(field, "every coordinate must be a finite number in [-" + num(kMaxCoordinate_m) + ", " +
                    num(kMaxCoordinate_m) + "] m (got " + vec(v) + ")");
}

}  // namespace

int Scenario::slots() const {
  const double ratio = horizon_s / slot_s;
  if (std::isnan(ratio) || ratio <= 0.0) return 0;
  // Saturate instead of overflowing; validate() rejects anything above kMaxSlots anyway.
  if (ratio >= static_cast<double>(std::numeric_limits<int>::max())) return std::numeric_limits<int>::max();
  return static_cast<int>(std::llround(ratio));
}

bool Scenario::has_eve_uncertainty() const {
  for (double r : eve_uncertainty_m)
    if (r > 0.0) return true;
  return false;
}

double Scenario::ref_snr() const { return std::pow(10.0, ref_snr_db / 10.0); }

double Scenario::usable_energy_j() const {
  if (!max_energy_j) return std::numeric_limits<double>::infinity();
  return *max_energy_j - energy_reserve_j.value_or(0.0) - (initial_state ? initial_state->propulsion_energy_j : 0.0);
}
namespace {
// Mission budget left per second of the horizon after `spent_j` in the slots flown.
// A flown part that used the budget up (to the evaluator's tolerance) leaves a floor, which keeps
// the subproblems' budget units finite and costs the whole mission at most that fraction.
double remaining_budget_w(double budget_w, const Scenario& s, double spent_j) {
  if (!s.initial_state) return budget_w;
  const double left = (budget_w * (s.initial_state->elapsed_s + s.horizon_s) - spent_j) / s.horizon_s;
  return std::max(left, kMinRemainingBudgetFraction * budget_w);
}
}  // namespace

double Scenario::source_budget_w() const {
  return remaining_budget_w(dbm_to_w(source_power_dbm), *this, initial_state ? initial_state->source_energy_j : 0.0);
}
double Scenario::relay_budget_w() const {
  return remaining_budget_w(dbm_to_w(relay_power_dbm), *this, initial_state ? initial_state->relay_energy_j : 0.0);
}

bool point_clear(const Scenario& s, const Vec2& p, double margin_m) {
  if (s.flight_area && !s.flight_area->contains(p)) return false;
  for (const NoFlyZone& zone : s.no_fly_zones)
    if (penetration_m(zone, p, s.clearance_m) > -margin_m) return false;
  return true;
}

double dbm_to_w(double dbm) { return std::pow(10.0, (dbm - 30.0) / 10.0); }

void validate(const Scenario& s) {
  validate_scene(s);
  // A fixed endpoint must be a place the UAV may be.
  auto check_endpoint = [&](const char* name, const std::optional<Vec2>& point) {
    if (!point) return;
    if (s.flight_area && !s.flight_area->contains(*point))
      fail(name, vec(*point) + " lies outside flight_area");
    for (size_t i = 0; i < s.no_fly_zones.size(); ++i) {
      if (penetration_m(s.no_fly_zones[i], *point, s.clearance_m) > 0.0)
        fail(name, vec(*point) + " lies inside no_fly_zones[" + std::to_string(i) + "] (inflated by clearance_m " +
                       num(s.clearance_m) + ")");
    }
  };
  check_endpoint("start", s.start);
  check_endpoint("end", s.end);
}

void validate_scene(const Scenario& s) {
  // Ground nodes.
  require_coordinates("alice", s.alice);
  require_coordinates("bob", s.bob);
  if (s.eves.empty() || static_cast<int>(s.eves.size()) > kMaxEves) {
    fail("eves", "must list between 1 and " + std::to_string(kMaxEves) + " eavesdroppers (got " +
                     std::to_string(s.eves.size()) + ")");
  }
  for (std::size_t k = 0; k < s.eves.size(); ++k) {
    require_coordinates("eves[" + std::to_string(k) + "]", s.eves[k]);
  }
  if (!s.eve_uncertainty_m.empty() && s.eve_uncertainty_m.size() != s.eves.size()) {
    fail("eve_uncertainty_m", "must be empty or hold one radius per eve (" + std::to_string(s.eves.size()) +
                                  " eves, got " + std::to_string(s.eve_uncertainty_m.size()) + " radii)");
  }
  for (std::size_t k = 0; k < s.eve_uncertainty_m.size(); ++k) {
    require_range("eves[" + std::to_string(k) + "].uncertainty_radius_m", s.eve_uncertainty_m[k], 0.0,
                  kMaxEveUncertainty_m, "m");
  }

  // UAV altitude: positive and at least kMinAltitudeClearance_m above every ground node.
  require_positive("altitude_m", s.altitude_m);
  if (s.altitude_m > kMaxCoordinate_m)
    fail("altitude_m", "must be at most " + num(kMaxCoordinate_m) + " m (got " + num(s.altitude_m) + ")");
  auto above = [&](const std::string& name, const Vec3& p) {
    if (!(s.altitude_m - p.z() >= kMinAltitudeClearance_m)) {
      fail("altitude_m", "must be at least " + num(kMinAltitudeClearance_m) +
                             " m above every ground node (got " + num(s.altitude_m) + ", but " + name +
                             " z = " + num(p.z()) + ")");
    }
  };
  above("alice", s.alice);
  above("bob", s.bob);
  for (std::size_t k = 0; k < s.eves.size(); ++k) above("eves[" + std::to_string(k) + "]", s.eves[k]);

  // Time and speed.
  require_positive("horizon_s", s.horizon_s);
  if (s.horizon_s > kMaxHorizon_s) fail("horizon_s", "must be at most " + num(kMaxHorizon_s) + " s (got " + num(s.horizon_s) + ")");
  require_positive("slot_s", s.slot_s);
  require_positive("max_speed_mps", s.max_speed_mps);
  if (s.max_speed_mps > kMaxSpeed_mps)
    fail("max_speed_mps", "must be at most " + num(kMaxSpeed_mps) + " m/s (got " + num(s.max_speed_mps) + ")");
  const double ratio = s.horizon_s / s.slot_s;
  if (!std::isfinite(ratio) || ratio >= static_cast<double>(kMaxSlots) + 0.5) {
    fail("slot_s", "N = round(horizon_s / slot_s) = " + num(std::round(ratio)) + " exceeds the cap of " +
                       std::to_string(kMaxSlots) +
                       " slots; increase slot_s or shorten horizon_s");
  }
  const int n = s.slots();
  if (n < 2) {
    fail("slot_s", "N = round(horizon_s / slot_s) must be >= 2 slots (got N = " + std::to_string(n) +
                       " from horizon_s " + num(s.horizon_s) + " and slot_s " + num(s.slot_s) +
                       "); decrease slot_s or lengthen horizon_s");
  }
  if (!std::isfinite(s.step_m())) fail("max_speed_mps", "max_speed_mps * slot_s must be finite");

  // Endpoints: finite, and reachable. The mobility chain start -> q1 .. qN -> end has N+1 moves of
  // at most V = max_speed_mps * slot_s each.
  if (s.start) require_coordinates("start", *s.start);
  if (s.end) require_coordinates("end", *s.end);
  if (s.start && s.end) {
    const double dist = (*s.end - *s.start).norm();
    const double reach = (n + 1) * s.step_m();
    if (dist > reach * (1.0 + 1e-12)) {
      fail("start/end", "horizontal distance " + num(dist) + " m exceeds the reach (N+1) * max_speed_mps * slot_s = " +
                            num(reach) + " m; lengthen horizon_s, raise max_speed_mps or move start/end closer");
    }
  }

  // Power and channel.
  require_range("source_power_dbm", s.source_power_dbm, -100.0, 60.0, "dBm");
  require_range("relay_power_dbm", s.relay_power_dbm, -100.0, 60.0, "dBm");
  require_range("ref_snr_db", s.ref_snr_db, 0.0, 200.0, "dB");
  if (s.bandwidth_hz) require_positive("bandwidth_hz", *s.bandwidth_hz);

  validate_airspace(s);
  validate_family_keys(s);
  validate(s.vehicle);
  if (s.objective == Objective::kSecrecyEnergyEfficiency && s.vehicle.propulsion.kind != PropulsionKind::kRotaryWing)
    fail("objective", "secrecy_energy_efficiency is supported for vehicle.propulsion rotary_wing only (got " +
                          std::string(propulsion_name(s.vehicle.propulsion.kind)) +
                          "; the fixed wing's c2 / V term needs its own convex bound)");
  // The reference is sampled over the whole flight: keep reference.csv and ~trajectory bounded.
  const double reference_samples = (s.horizon_s + 3.0 * s.slot_s) * s.vehicle.setpoint_rate_hz;
  if (!(reference_samples <= kMaxReferenceSamples))
    fail("vehicle.setpoint_rate_hz", "gives " + num(std::ceil(reference_samples)) + " reference samples over the flight; at most " +
                                         num(kMaxReferenceSamples) + " (lower the rate or shorten horizon_s)");
  if (s.initial_state) validate_initial_state(s);
}

void validate_initial_state(const Scenario& s) {
  const InitialState& st = *s.initial_state;
  const std::string f = "initial_state.";
  if (!s.start) fail("start", "must be fixed (the UAV's position) when an initial_state is given");
  if (!std::isfinite(st.elapsed_s) || st.elapsed_s < 0.0)
    fail(f + "elapsed_s", "must be a finite number >= 0 (got " + num(st.elapsed_s) + ")");
  auto velocity = [&](const std::string& field, const Vec2& v) {
    if (!v.allFinite()) fail(f + field, "every component must be a finite number (got " + vec(v) + ")");
    if (v.norm() > s.max_speed_mps * (1.0 + 1e-9))
      fail(f + field, "speed " + num(v.norm()) + " m/s exceeds max_speed_mps " + num(s.max_speed_mps));
  };
  velocity("velocity_mps", st.velocity_mps);
  if (st.flown_velocity_mps) velocity("flown_velocity_mps", *st.flown_velocity_mps);
  auto nonnegative = [&](const std::string& field, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(f + field, "must be a finite number >= 0 (got " + num(v) + ")");
  };
  nonnegative("relay_received_bits_per_hz", st.relay_received_bits_per_hz);
  nonnegative("relay_buffer_bits_per_hz", st.relay_buffer_bits_per_hz);
  nonnegative("propulsion_energy_j", st.propulsion_energy_j);
  if (st.relay_buffer_bits_per_hz > st.relay_received_bits_per_hz * (1.0 + 1e-12))
    fail(f + "relay_buffer_bits_per_hz", "must not exceed relay_received_bits_per_hz " +
                                             num(st.relay_received_bits_per_hz) + " (got " +
                                             num(st.relay_buffer_bits_per_hz) + ")");
  if (st.eve_information_bits_per_hz.size() != s.eves.size())
    fail(f + "eve_information_bits_per_hz", "must list one value per eve (" + std::to_string(s.eves.size()) +
                                                ", got " + std::to_string(st.eve_information_bits_per_hz.size()) + ")");
  for (size_t k = 0; k < s.eves.size(); ++k) {
    const std::string field = "eve_information_bits_per_hz[" + std::to_string(k) + "]";
    nonnegative(field, st.eve_information_bits_per_hz[k]);
    // Eve cannot have overheard more than the relay received: the flown part broke her chain.
    if (st.eve_headroom_bits_per_hz(k) < -1e-9 * std::max(1.0, st.relay_received_bits_per_hz))
      fail(f + field, "must not exceed relay_received_bits_per_hz " + num(st.relay_received_bits_per_hz) + " (got " +
                          num(st.eve_information_bits_per_hz[k]) + ")");
  }
  nonnegative("source_energy_j", st.source_energy_j);
  nonnegative("relay_energy_j", st.relay_energy_j);
  // The flown part may use the mission budget up to the feasibility tolerance (1e-6), not more.
  auto within_budget = [&](const std::string& field, double spent_j, double budget_w) {
    const double mission_j = budget_w * (st.elapsed_s + s.horizon_s);
    if (spent_j > mission_j * (1.0 + 1e-6))
      fail(f + field, "the slots flown spent " + num(spent_j) + " J, more than the mission budget " + num(mission_j) +
                          " J");
  };
  within_budget("source_energy_j", st.source_energy_j, dbm_to_w(s.source_power_dbm));
  within_budget("relay_energy_j", st.relay_energy_j, dbm_to_w(s.relay_power_dbm));
}

void validate_airspace(const Scenario& s) {
  if (static_cast<int>(s.no_fly_zones.size()) > kMaxNoFlyZones) {
    fail("no_fly_zones", "at most " + std::to_string(kMaxNoFlyZones) + " zones (got " +
                             std::to_string(s.no_fly_zones.size()) + ")");
  }
  for (size_t i = 0; i < s.no_fly_zones.size(); ++i)
    validate_zone(s.no_fly_zones[i], "no_fly_zones[" + std::to_string(i) + "]");
  require_range("clearance_m", s.clearance_m, 0.0, kMaxLength_m, "m");
  if (s.flight_area) validate_flight_area(*s.flight_area, "flight_area");
}

}  // namespace uav_relay_planner
