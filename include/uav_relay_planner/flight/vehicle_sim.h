// A simulated vehicle that tracks a FlightReference (flight/reference.h) in wind, and the secrecy
// its actual flight realizes. ROS-free: relay_fly runs it in batch (fly()), a ROS node can step it
// on its own timer (VehicleSim::step) and feed RealizedLinks as it goes.
//
// The model, and why:
//  - a point mass in the horizontal plane; z is held at the reference's z (the planner fixes the
//    altitude; a climb is the reference's, not a tracking problem);
//  - the controller commands a = a_ref + kp (p_ref - p_meas) + kd (v_ref - v), saturated to the
//    acceleration limit (the scenario's max_accel_mps2, else a default), the limit the planner
//    planned with; p_meas is the true position plus optional white noise;
//  - drag acts on the air-relative velocity, -c (v - w). The autopilot cancels the drag it can
//    see, c v at its ground velocity, as if the air were still (it does not know the wind), so
//    the net acceleration is a + c w: the wind is a disturbance the feedback must reject and the
//    acceleration limit stays the planner's kinematic one (a quadrotor's thrust margin pays for
//    the drag);
//  - wind w = mean + gust, the gust a first-order Gauss-Markov process per axis (stationary
//    standard deviation gust_mps, time constant gust_tau_s), from a seeded std::mt19937;
//  - each step holds the acceleration (exact for constant acceleration over the step), then the
//    ground speed is clipped to max_speed_mps.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "uav_relay_planner/flight/reference.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

// The tracking loop and the airframe.
struct TrackingParams {
  // Position loop bandwidth [rad/s]: kp = w^2, kd = 2 zeta w. 1.5 rad/s is a gentle outer loop
  // for a quadrotor position controller (the attitude loop is ~10x faster, not modelled).
  double bandwidth_radps = 1.5;
  double damping = 1.0;                  // zeta: critically damped, no overshoot of the reference
  double default_max_accel_mps2 = 10.0;  // acceleration limit when the scenario sets none [m/s^2]
  double drag_per_s = 0.3;               // linear drag coefficient c [1/s] (small quadrotor: 0.2-0.5)
  double step_hz = 100.0;                // integration rate [Hz]; fly() rounds it up so steps tile a slot
  double kp() const { return bandwidth_radps * bandwidth_radps; }  // [1/s^2]
  double kd() const { return 2.0 * damping * bandwidth_radps; }     // [1/s]
};

// The disturbances: wind and measurement noise.
struct WindParams {
  Vec2 mean_mps = Vec2::Zero();  // mean wind, ENU [m/s] (0 = still air)
  double gust_mps = 0.0;         // gust standard deviation per axis [m/s] (0 = steady wind)
  double gust_tau_s = 2.0;       // gust correlation time [s]
  double position_noise_m = 0.0;  // std of the white noise on the position the controller sees [m]
  std::uint32_t seed = 1;        // gusts and noise draw from generators seeded by it
};

// Throws InputError naming the field ("tracking.bandwidth_radps: must be > 0").
void validate(const TrackingParams& tracking);
void validate(const WindParams& wind);

// The vehicle at one instant.
struct VehicleState {
  double t_s = 0.0;                        // mission time [s]
  Vec3 position_m = Vec3::Zero();          // true position
  Vec3 velocity_mps = Vec3::Zero();        // true ground velocity (z: the reference's)
  Vec2 wind_mps = Vec2::Zero();            // wind during the step that ended here
  Vec2 commanded_accel_mps2 = Vec2::Zero();  // saturated command of that step
  double demanded_accel_mps2 = 0.0;        // |command| before saturation
  double tracking_error_m = 0.0;           // |p - p_ref(t)|, true position, 3-D
};

// The tracker, stepped by its owner. It holds a copy of the reference; mission time t maps to
// the reference's clock as t - reference_start_s (0 for a plan flown from its own t = 0).
class VehicleSim {
 public:
  VehicleSim(const Scenario& scenario, const FlightReference& reference, const TrackingParams& tracking = {},
             const WindParams& wind = {}, double reference_start_s = 0.0);

  // Puts the vehicle at a state (e.g. from odometry) at mission time t_s. The wind keeps its
  // state and random sequence (they are drawn from the stationary distribution at construction).
  void reset(double t_s, const Vec3& position_m, const Vec3& velocity_mps);
  // On the reference at t_s (position and velocity): a perfect start.
  void reset_on_reference(double t_s);
  // Swaps the tracked reference (a replan) without touching the vehicle.
  void set_reference(const FlightReference& reference, double reference_start_s);

  // Advances from t_mission_s to t_mission_s + dt_s (in sub-steps no longer than 1 / step_hz)
  // and returns the state there. The state's own clock is set to t_mission_s first, so a caller
  // with its own timer drives it. Throws InputError for dt_s <= 0 or non-finite times.
  const VehicleState& step(double dt_s, double t_mission_s);

  const VehicleState& state() const { return state_; }
  const FlightReference& reference() const { return reference_; }
  double reference_start_s() const { return reference_start_s_; }
  double max_accel_mps2() const { return max_accel_mps2_; }

 private:
  void substep(double dt_s);

  FlightReference reference_;
  double reference_start_s_ = 0.0;
  TrackingParams tracking_;
  WindParams wind_;
  double max_accel_mps2_ = 10.0;
  double max_speed_mps_ = 50.0;
  VehicleState state_;
  Vec2 gust_mps_ = Vec2::Zero();
  std::mt19937 gust_rng_;
  std::mt19937 noise_rng_;
};

// The vehicle profile's propulsion power at the vehicle's airspeed |velocity - wind| [W]: the
// model is level flight in still air, so a headwind costs more than the ground speed says.
double propulsion_power_w(const Scenario& scenario, const VehicleState& state);

// What the relay's links realize when the plan's powers are sent from the actual positions.
struct RealizedInformation {
  // Per slot n, each link's rate averaged over slot n's window [bits/s/Hz].
  std::vector<double> rate_relay, rate_bob;
  std::vector<std::vector<double>> rate_eve_each;  // [k][n]
  // The causality chains on those rates, per slot, in the core's rate-sum unit (bits/Hz / slot_s):
  std::vector<double> delivered_bob;                // min(R_b, what the relay holds)
  std::vector<std::vector<double>> learnt_eve;      // [k][n] min(R_e,k, what eve k has not heard yet)
  std::vector<double> relay_buffer;                 // held after slot n (received - forwarded)
  double received_total = 0.0;                      // the horizon's reception, sum R_r
  double delivered_total = 0.0;                     // sum delivered_bob
  double shortfall_total = 0.0;                     // sum (R_b - delivered_bob): Bob's rate the relay could not fill
  // Secrecy as the evaluator sums it, per slot: sum_n (delivered_bob[n] - max_k learnt_eve[k][n]);
  // on a plan whose chains hold it is the evaluator's sum_n (R_b - max_k R_e,k).
  double secrecy_rate_sum = 0.0;
  double secrecy_bits_per_hz = 0.0;                 // the same * slot_s
};

// Both causality chains on given per-slot rates, from the scenario's InitialState when resumed
// (relay_buffer, relay_received, eve_information) and from empty buffers with the relay silent in
// slot 0 otherwise (Scenario::first_relay_slot). The relay forwards in slot n only what it
// received in slots before n.
RealizedInformation causal_information(const Scenario& scenario, const std::vector<double>& rate_relay,
                                       const std::vector<double>& rate_bob,
                                       const std::vector<std::vector<double>>& rate_eve_each);

// Accumulates the plan's link rates along an actual flight: each interval between two states is
// integrated (trapezoid in time) into the slot windows it overlaps (reference.slot_window_start_s(n)
// + reference_start_s, slot_s long); a window is averaged over its full slot_s, so one not yet
// flown through counts only what has been flown. Rates use the actual z.
class RealizedLinks {
 public:
  RealizedLinks(const Scenario& scenario, const Plan& plan, const FlightReference& reference,
                double reference_start_s = 0.0);
  void add(double t0_s, const Vec3& p0_m, double t1_s, const Vec3& p1_m);
  RealizedInformation result() const;

 private:
  struct Rates {
    double relay = 0.0, bob = 0.0;
    std::vector<double> eve;
  };
  Rates rates_at(int slot, const Vec3& p) const;

  const Scenario* scenario_;
  std::vector<double> source_power_w_, relay_power_w_;
  double first_window_s_ = 0.0;
  double slot_s_ = 1.0;
  std::vector<double> relay_integral_, bob_integral_;  // [n] rate * s
  std::vector<std::vector<double>> eve_integral_;      // [k][n]
};

// One flown sample.
struct FlightSample {
  double t_s = 0.0;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  double tracking_error_m = 0.0;
  Vec2 commanded_accel_mps2 = Vec2::Zero();
};

struct FlightOptions {
  TrackingParams tracking;
  WindParams wind;
  Vec2 start_offset_m = Vec2::Zero();  // start this far off the reference's first point (0 = perfect start)
  // An upset: at mission time upset_at_s the vehicle is displaced by upset_m (a gust front, an
  // avoidance manoeuvre), its velocity kept; negative = none.
  double upset_at_s = -1.0;
  Vec2 upset_m = Vec2::Zero();
};

// The upset of `options` if it falls in the step [t0_s, t0_s + h_s): displaces the simulated
// vehicle at the step's end. fly() and fly_closed_loop() call it after each step.
void apply_upset(const FlightOptions& options, double t0_s, double h_s, VehicleSim& sim);

struct FlightResult {
  double planned_secrecy_bits_per_hz = 0.0;   // evaluator: sum_n (R_b - max_k R_e,k) * slot_s
  double realized_secrecy_bits_per_hz = 0.0;  // RealizedInformation::secrecy_bits_per_hz
  double realized_ratio = 1.0;                // realized / planned (1 when planned is 0)
  double max_tracking_error_m = 0.0;
  double mean_tracking_error_m = 0.0;         // over the samples
  double worst_commanded_accel_mps2 = 0.0;    // after saturation (<= the limit)
  double worst_demanded_accel_mps2 = 0.0;     // before it
  double saturated_fraction = 0.0;            // share of steps whose demand passed the limit
  double accel_limit_mps2 = 0.0;              // the limit flown with
  double energy_used_j = 0.0;                 // propulsion energy at the airspeed |v - wind| [J]
  double planned_energy_j = 0.0;              // the plan's (evaluator: move by move) [J]
  double step_s = 0.0;
  RealizedInformation realized;
  std::vector<FlightSample> samples;          // every step, t = 0 to the reference's end
};

// Builds a FlightResult from a flight's states, step by step: the samples, the propulsion energy
// (trapezoid at the airspeed), the accelerations and the saturated share; finish() adds the
// tracking statistics, realize() the realized secrecy. fly() and fly_closed_loop() share it.
class FlightRecorder {
 public:
  FlightRecorder(const Scenario& scenario, FlightResult& result, const VehicleState& first);
  void step(const VehicleState& state, double h_s);  // after each step of h_s seconds
  void finish();
  void realize(const RealizedInformation& realized);

 private:
  void record(const VehicleState& state);
  const Scenario* scenario_;
  FlightResult* result_;
  double power_w_ = 0.0;
  int steps_ = 0, saturated_ = 0;
};

// Flies the plan's reference from t = 0 (on it, plus start_offset_m) to its end. Throws
// InputError when the plan does not match the scenario or a parameter is out of range.
FlightResult fly(const Scenario& scenario, const Plan& plan, const FlightOptions& options = {});

// flown.csv: a header line t_s,x_m,y_m,z_m,vx_mps,vy_mps,tracking_error_m, one row per sample, %.17g.
std::string format_flown_csv(const std::vector<FlightSample>& samples);

}  // namespace uav_relay_planner
