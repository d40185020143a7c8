// Where a scenario's horizon begins in a mission already under way: the state carried over from
// the slots flown before it (replanning, splice.h). A scenario without one starts from rest with
// empty buffers, as the paper's does. ROS-free.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace uav_relay_planner {

using Vec2 = Eigen::Vector2d;

// The UAV's position at the splice is the scenario's fixed `start` (required with a state).
// Every causality chain of the horizon starts from this state instead of from zero:
//   Bob:    sum_{i<=n} R_b[i] <= relay_buffer + sum_{i<n} R_r[i]
//   Eve k:  eve_information[k] + sum_{i<=n} R_e,k[i] <= relay_received + sum_{i<n} R_r[i]
// so, unlike a fresh mission, the relay may send in the horizon's first slot. Information is in
// the core's bits/Hz: sums of per-slot rates (times slot_s and the bandwidth for bits).
struct InitialState {
  double elapsed_s = 0.0;                 // mission time already flown [s]; the budgets are per mission
  Vec2 velocity_mps = Vec2::Zero();       // UAV velocity at the start [m/s]: the last flown move's,
                                          // or a measured one (odometry)
  std::optional<Vec2> flown_velocity_mps;  // with a measured velocity_mps: the kept slots' last
                                           // move [m/s], which the whole mission's path implies
  double relay_received_bits_per_hz = 0.0;  // everything the relay has received so far
  double relay_buffer_bits_per_hz = 0.0;    // received but not yet forwarded to Bob
  std::vector<double> eve_information_bits_per_hz;  // per eve (one per scenario eve): overheard so far
  double source_energy_j = 0.0;           // energy Alice has spent so far [J]
  double relay_energy_j = 0.0;            // energy the relay has spent so far [J]
  double propulsion_energy_j = 0.0;       // propulsion energy the flown part used [J]: a battery
                                          // budget (max_energy_j) is per mission, so it counts

  // The same information counted in slots `factor` times as long (a coarser mesh: factor < 1).
  void rescale_information(double factor) {
    relay_received_bits_per_hz *= factor;
    relay_buffer_bits_per_hz *= factor;
    for (double& e : eve_information_bits_per_hz) e *= factor;
  }

  // What the causality chain of Bob / eve k may still take beyond the horizon's own reception.
  double bob_headroom_bits_per_hz() const { return relay_buffer_bits_per_hz; }
  double eve_headroom_bits_per_hz(size_t k) const {
    return relay_received_bits_per_hz - eve_information_bits_per_hz[k];
  }
};

}  // namespace uav_relay_planner
