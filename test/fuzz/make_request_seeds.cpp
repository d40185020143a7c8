// Writes serialized uav_relay_planner::PlanRelayRequest seeds for fuzz_plan_request, one file per
// request: valid requests (the README's example, free endpoints, several eves, every mode) and
// invalid ones (NaN, negative, huge N, no eves, too many eves, both endpoint flags, unknown mode,
// bad iteration caps). Built against the current .srv, so the seeds always match its layout; only
// the long-standing fields are set (the others stay at their defaults: 0, false, empty).
//
// Usage: make_request_seeds OUTDIR
#include <ros/serialization.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"

namespace {

using Request = uav_relay_planner::PlanRelayRequest;

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

// The README's example: the paper's nodes, every setting left at 0 = the node's default.
Request paper() {
  Request r;
  r.alice = point(0, 0, 0);
  r.bob = point(2000, 0, 0);
  r.eves.push_back(point(1000, 100, 0));
  return r;
}

bool write(const std::string& dir, const std::string& name, const Request& r) {
  const uint32_t n = ros::serialization::serializationLength(r);
  std::vector<uint8_t> buf(n);
  ros::serialization::OStream out(buf.data(), n);
  ros::serialization::serialize(out, r);
  std::ofstream f(dir + "/" + name + ".bin", std::ios::binary);
  f.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::string, Request>> seeds;

  seeds.emplace_back("valid_paper_defaults", paper());
  {
    Request r = paper();
    r.slot_s = 4.0;
    seeds.emplace_back("valid_readme_slot4", r);
  }
  {
    Request r = paper();
    r.free_start = true;
    r.free_end = true;
    r.mode = "trajectory";
    seeds.emplace_back("valid_free_endpoints", r);
  }
  {
    Request r = paper();
    r.fixed_start = true;
    r.start = point(200, -100, 0);
    r.fixed_end = true;
    r.end = point(1800, -100, 0);
    r.altitude_m = 120;
    r.horizon_s = 60;
    r.slot_s = 1;
    r.max_speed_mps = 40;
    r.source_power_dbm = 15;
    r.relay_power_dbm = 5;
    r.ref_snr_db = 70;
    r.max_outer_iterations = 5;
    r.max_inner_iterations = 5;
    r.ipopt_max_iterations = 100;
    r.time_limit_s = 10;
    r.mode = "ao";
    seeds.emplace_back("valid_every_field", r);
  }
  {
    Request r = paper();
    r.eves.push_back(point(500, -80, 0));
    r.eves.push_back(point(1500, 300, 10));
    r.mode = "joint";
    seeds.emplace_back("valid_three_eves", r);
  }
  for (const char* mode : {"power", "static", "ferry"}) {
    Request r = paper();
    r.mode = mode;
    seeds.emplace_back(std::string("valid_mode_") + mode, r);
  }

  {
    Request r = paper();
    r.slot_s = nan;
    seeds.emplace_back("invalid_nan_slot", r);
  }
  {
    Request r = paper();
    r.alice.x = inf;
    seeds.emplace_back("invalid_inf_alice", r);
  }
  {
    Request r = paper();
    r.horizon_s = -5;
    seeds.emplace_back("invalid_negative_horizon", r);
  }
  {
    Request r = paper();
    r.slot_s = 1e-6;  // N = 1e8
    seeds.emplace_back("invalid_huge_n", r);
  }
  {
    Request r = paper();
    r.eves.clear();
    seeds.emplace_back("invalid_no_eves", r);
  }
  {
    Request r = paper();
    for (int k = 0; k < 16; ++k) r.eves.push_back(point(100.0 * k, 50, 0));
    seeds.emplace_back("invalid_17_eves", r);
  }
  {
    Request r = paper();
    r.free_start = true;
    r.fixed_start = true;
    seeds.emplace_back("invalid_both_start_flags", r);
  }
  {
    Request r = paper();
    r.fixed_start = true;
    r.start = point(-1e6, 0, 0);
    r.fixed_end = true;
    r.end = point(1e6, 0, 0);
    seeds.emplace_back("invalid_unreachable_end", r);
  }
  {
    Request r = paper();
    r.mode = "warp";
    seeds.emplace_back("invalid_mode", r);
  }
  {
    Request r = paper();
    r.max_outer_iterations = -1;
    r.ipopt_max_iterations = std::numeric_limits<int32_t>::max();
    seeds.emplace_back("invalid_iteration_caps", r);
  }
  {
    Request r = paper();
    r.altitude_m = 10;
    r.eves[0].z = 50;
    seeds.emplace_back("invalid_eve_above_uav", r);
  }
  {
    Request r = paper();
    r.source_power_dbm = 1e300;
    r.ref_snr_db = -1;
    r.time_limit_s = -1;
    seeds.emplace_back("invalid_ranges", r);
  }

  for (const auto& [name, r] : seeds) {
    if (!write(dir, name, r)) {
      std::fprintf(stderr, "make_request_seeds: cannot write %s/%s.bin\n", dir.c_str(), name.c_str());
      return 1;
    }
  }
  std::printf("make_request_seeds: wrote %zu seeds to %s\n", seeds.size(), dir.c_str());
  return 0;
}
