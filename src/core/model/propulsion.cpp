// Propulsion power models and path energy (propulsion.h).
#include "uav_relay_planner/model/propulsion.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"

namespace uav_relay_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_in(const std::string& field, double v, double lo, double hi, const std::string& unit, bool open_low) {
  const bool ok = std::isfinite(v) && (open_low ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw InputError(field, "must be a finite number in " + std::string(open_low ? "(" : "[") + format_number(lo) +
                     ", " + format_number(hi) + "]" + (unit.empty() ? "" : " " + unit) + " (got " + format_number(v) +
                     ")");
}

// argmin f over [lo, hi]: a coarse scan finds the best cell (so a non-unimodal f from odd
// parameters still gives the global minimum of the scan), golden-section search refines it.
double minimise(const std::function<double(double)>& f, double lo, double hi) {
  constexpr int kCells = 2000;
  int best = 0;
  double best_f = kInf;
  for (int i = 0; i <= kCells; ++i) {
    const double fi = f(lo + (hi - lo) * i / kCells);
    if (fi < best_f) best_f = fi, best = i;
  }
  double a = lo + (hi - lo) * std::max(0, best - 1) / kCells;
  double b = lo + (hi - lo) * std::min(kCells, best + 1) / kCells;
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 200 && b - a > 1e-12 * std::max(1.0, b); ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - r * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + r * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

// The induced-power factor g(V) = sqrt(1 + x^2) - x, x = V^2 / (2 v0^2), written 1 / (sqrt(1 + x^2) + x)
// so it does not cancel at high speed (at 50 m/s x = 77).
double induced_factor(double v0, double speed, double* root = nullptr) {
  const double x = speed * speed / (2.0 * v0 * v0);
  const double s = std::sqrt(1.0 + x * x);
  if (root) *root = s;
  return 1.0 / (s + x);
}

}  // namespace

const char* propulsion_name(PropulsionKind kind) {
  return kind == PropulsionKind::kFixedWing ? "fixed_wing" : "rotary_wing";
}

PropulsionKind parse_propulsion(const std::string& name, const std::string& field) {
  if (name == "rotary_wing") return PropulsionKind::kRotaryWing;
  if (name == "fixed_wing") return PropulsionKind::kFixedWing;
  throw InputError(field, "must be rotary_wing or fixed_wing (got '" + name + "')");
}

double RotaryWingParams::tip_speed_mps() const { return blade_angular_velocity_radps * rotor_radius_m; }

double RotaryWingParams::blade_profile_power_w() const {
  return profile_drag_coefficient / 8.0 * air_density_kg_m3 * rotor_solidity * rotor_disc_area_m2 *
         std::pow(blade_angular_velocity_radps * rotor_radius_m, 3);
}

double RotaryWingParams::induced_power_w() const {
  return (1.0 + induced_power_correction) * std::pow(weight_n, 1.5) / std::sqrt(2.0 * air_density_kg_m3 * rotor_disc_area_m2);
}

double RotaryWingParams::hover_induced_velocity_mps() const {
  return std::sqrt(weight_n / (2.0 * air_density_kg_m3 * rotor_disc_area_m2));
}

double power_w(const RotaryWingParams& p, double speed) {
  const double v = std::abs(speed);
  const double u = p.tip_speed_mps();
  const double parasite = 0.5 * p.fuselage_drag_ratio * p.air_density_kg_m3 * p.rotor_solidity * p.rotor_disc_area_m2;
  return p.blade_profile_power_w() * (1.0 + 3.0 * v * v / (u * u)) +
         p.induced_power_w() * std::sqrt(induced_factor(p.hover_induced_velocity_mps(), v)) + parasite * v * v * v;
}

double dpower_dspeed(const RotaryWingParams& p, double speed) {
  const double v = std::abs(speed), sign = speed < 0.0 ? -1.0 : 1.0;
  const double u = p.tip_speed_mps();
  const double v0 = p.hover_induced_velocity_mps();
  const double parasite = 0.5 * p.fuselage_drag_ratio * p.air_density_kg_m3 * p.rotor_solidity * p.rotor_disc_area_m2;
  double root = 1.0;
  const double g = induced_factor(v0, v, &root);
  // d g / dV = (V / v0^2) (x / sqrt(1 + x^2) - 1) = -(V / v0^2) g / sqrt(1 + x^2).
  const double d_sqrt_g = -(v / (v0 * v0)) * std::sqrt(g) / (2.0 * root);
  return sign * (p.blade_profile_power_w() * 6.0 * v / (u * u) + p.induced_power_w() * d_sqrt_g + 3.0 * parasite * v * v);
}

double power_w(const FixedWingParams& p, double speed) {
  const double v = std::abs(speed);
  if (v == 0.0) return kInf;
  return p.c1_kg_per_m * v * v * v + p.c2_kg_m3_per_s4 / v;
}

double dpower_dspeed(const FixedWingParams& p, double speed) {
  const double v = std::abs(speed), sign = speed < 0.0 ? -1.0 : 1.0;
  if (v == 0.0) return -kInf;
  return sign * (3.0 * p.c1_kg_per_m * v * v - p.c2_kg_m3_per_s4 / (v * v));
}

double PropulsionModel::power_w(double speed) const {
  return kind == PropulsionKind::kFixedWing ? uav_relay_planner::power_w(fixed_wing, speed)
                                            : uav_relay_planner::power_w(rotary_wing, speed);
}

double PropulsionModel::dpower_dspeed(double speed) const {
  return kind == PropulsionKind::kFixedWing ? uav_relay_planner::dpower_dspeed(fixed_wing, speed)
                                            : uav_relay_planner::dpower_dspeed(rotary_wing, speed);
}

double PropulsionModel::hover_power_w() const { return power_w(0.0); }

double PropulsionModel::slowest_speed_mps() const {
  return kind == PropulsionKind::kFixedWing ? fixed_wing.min_speed_mps : 0.0;
}

namespace {
// An upper end of the speed search far above both optima: the rotor tip speed (the rotary model
// holds for advance ratios V / U_tip well below 1), or 4x the fixed wing's analytic most-range
// speed (c2 / c1)^(1/4).
double search_top_mps(const PropulsionModel& m) {
  if (m.kind == PropulsionKind::kFixedWing)
    return std::max(2.0 * m.fixed_wing.min_speed_mps, 4.0 * std::pow(m.fixed_wing.c2_kg_m3_per_s4 / m.fixed_wing.c1_kg_per_m, 0.25));
  return std::max(m.rotary_wing.tip_speed_mps(), 4.0 * m.rotary_wing.hover_induced_velocity_mps());
}
}  // namespace

double PropulsionModel::min_power_speed_mps() const {
  return minimise([this](double v) { return power_w(v); }, slowest_speed_mps(), search_top_mps(*this));
}

double PropulsionModel::max_range_speed_mps() const {
  // P / V is infinite at 0; start the search just above it.
  const double lo = std::max(slowest_speed_mps(), 1e-6);
  return minimise([this](double v) { return power_w(v) / v; }, lo, search_top_mps(*this));
}

void validate(const RotaryWingParams& p, const std::string& prefix) {
  const std::string f = prefix + "rotary_wing.";
  // Upper ends catch typos (a weight in grams, an area in cm^2), not real airframes.
  require_in(f + "weight_n", p.weight_n, 0.0, 1e6, "N", true);
  require_in(f + "air_density_kg_m3", p.air_density_kg_m3, 0.0, 10.0, "kg/m^3", true);
  require_in(f + "rotor_radius_m", p.rotor_radius_m, 0.0, 100.0, "m", true);
  require_in(f + "rotor_disc_area_m2", p.rotor_disc_area_m2, 0.0, 1e4, "m^2", true);
  require_in(f + "blade_angular_velocity_radps", p.blade_angular_velocity_radps, 0.0, 1e5, "rad/s", true);
  require_in(f + "rotor_solidity", p.rotor_solidity, 0.0, 1.0, "", true);
  require_in(f + "fuselage_drag_ratio", p.fuselage_drag_ratio, 0.0, 100.0, "", false);
  require_in(f + "profile_drag_coefficient", p.profile_drag_coefficient, 0.0, 1.0, "", false);
  require_in(f + "induced_power_correction", p.induced_power_correction, 0.0, 10.0, "", false);
}

void validate(const FixedWingParams& p, const std::string& prefix) {
  const std::string f = prefix + "fixed_wing.";
  require_in(f + "c1_kg_per_m", p.c1_kg_per_m, 0.0, 1e3, "kg/m", true);
  require_in(f + "c2_kg_m3_per_s4", p.c2_kg_m3_per_s4, 0.0, 1e9, "kg m^3/s^4", true);
  require_in(f + "min_speed_mps", p.min_speed_mps, 0.0, 1000.0, "m/s", true);
}

void validate(const PropulsionModel& m, const std::string& prefix) {
  validate(m.rotary_wing, prefix);
  validate(m.fixed_wing, prefix);
}

PathEnergy path_energy(const PropulsionModel& model, const std::vector<Eigen::Vector2d>& path, double slot_s) {
  PathEnergy out;
  const size_t moves = path.size() > 1 ? path.size() - 1 : 0;
  out.move_power_w.assign(moves, 0.0);
  for (size_t i = 0; i < moves; ++i) {
    const double speed = (path[i + 1] - path[i]).norm() / slot_s;
    if (speed < model.slowest_speed_mps()) {
      out.move_power_w[i] = kNaN;
      if (out.note.empty())
        out.note = "fixed wing cannot hover: move " + std::to_string(i + 1) + " at " + format_number(speed, 6) +
                   " m/s is slower than vehicle.fixed_wing.min_speed_mps " + format_number(model.slowest_speed_mps()) +
                   " m/s";
      continue;
    }
    out.move_power_w[i] = model.power_w(speed);
  }
  if (!out.defined()) {
    out.energy_j = out.mean_power_w = out.peak_power_w = kNaN;
    return out;
  }
  for (double p : out.move_power_w) {
    out.energy_j += p * slot_s;
    out.peak_power_w = std::max(out.peak_power_w, p);
  }
  out.mean_power_w = moves ? out.energy_j / (moves * slot_s) : 0.0;
  return out;
}

}  // namespace uav_relay_planner
