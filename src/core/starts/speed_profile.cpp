#include "uav_relay_planner/starts/speed_profile.h"

#include <algorithm>

namespace uav_relay_planner {

namespace {

// A profile that falls short of the distance by this relative amount still covers it (round-off).
constexpr double kCoverSlack = 1e-12;

double sum_of(const std::vector<double>& d) {
  double sum = 0.0;
  for (double x : d) sum += x;
  return sum;
}

}  // namespace

std::vector<double> ramp_profile_m(int moves, double a, double v, RampEnds ends) {
  std::vector<double> d(std::max(moves, 0));
  for (int k = 1; k <= moves; ++k) d[k - 1] = std::min({(k + ends.entry) * a, v, (moves + 1 - k + ends.exit) * a});
  return d;
}

int fewest_ramped_moves(double distance_m, double a, double v, RampEnds ends, int max_moves) {
  if (!(distance_m > 0.0)) return 0;
  for (int m = 1; m <= max_moves; ++m)
    if (sum_of(ramp_profile_m(m, a, v, ends)) >= distance_m * (1.0 - kCoverSlack)) return m;
  return -1;
}

std::vector<double> ramped_moves_m(double distance_m, int moves, double a, double v, RampEnds ends) {
  std::vector<double> d = ramp_profile_m(moves, a, v, ends);
  const double sum = sum_of(d);
  if (!(sum >= distance_m * (1.0 - kCoverSlack))) return {};
  for (double& x : d) x *= distance_m / sum;
  return d;
}

}  // namespace uav_relay_planner
