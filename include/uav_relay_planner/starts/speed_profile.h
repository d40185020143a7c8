// Move lengths along one straight edge under an acceleration limit (max_accel_mps2): the speed
// ramps by at most a = A slot_s^2 per move between an entry and an exit speed and cruises at no
// more than V. Shared by the data ferry's trip and the OMPL path's time parameterisation.
#pragma once

#include <vector>

namespace uav_relay_planner {

// The ends of a ramp in units of a: the first move is at most (1 + entry) a, the last at most
// (1 + exit) a. 0 = from / to hover; kFreeEnd = no bound (a path end, where the velocity is free).
struct RampEnds {
  double entry = 0.0;
  double exit = 0.0;
};
constexpr double kFreeEnd = 1e300;

// The profile of `moves` moves, d_k = min(v, (k + entry) a, (moves + 1 - k + exit) a), k = 1..moves:
// consecutive moves differ by at most a.
std::vector<double> ramp_profile_m(int moves, double a, double v, RampEnds ends);

// The fewest moves (at most max_moves) whose profile covers distance_m, or -1 if none does.
int fewest_ramped_moves(double distance_m, double a, double v, RampEnds ends, int max_moves);

// The profile of `moves` moves scaled down to cover distance_m exactly, which keeps every bound
// above (empty if the profile is shorter than the distance).
std::vector<double> ramped_moves_m(double distance_m, int moves, double a, double v, RampEnds ends);

}  // namespace uav_relay_planner
