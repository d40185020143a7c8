// Writes serialized uav_relay_planner::PlanRequest seeds for fuzz_plan_request, one file per
// request: valid requests (the README's example, free endpoints, several eves, every mode, every
// override) and invalid ones (NaN, negative, huge N, no eves, too many eves, unknown endpoint
// choice, unknown mode, malformed overrides, bad iteration caps). Built against the current .msg,
// so the seeds always match its layout.
//
// Usage: make_request_seeds OUTDIR
#include <ros/serialization.h>

#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "uav_relay_planner/PlanRequest.h"

namespace {

using Request = uav_relay_planner::PlanRequest;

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
  auto with = [&](const std::string& name, std::vector<std::string> overrides, uint8_t start = Request::ENDPOINT_DEFAULT,
                  uint8_t end = Request::ENDPOINT_DEFAULT, const std::string& mode = "") {
    Request r = paper();
    r.overrides = std::move(overrides);
    r.start = start;
    r.end = end;
    r.mode = mode;
    seeds.emplace_back(name, r);
  };
  with("valid_readme_slot4", {"slot_s: 4"});
  with("valid_free_endpoints", {}, Request::ENDPOINT_FREE, Request::ENDPOINT_FREE, "trajectory");
  with("valid_start_current", {"slot_s: 4"}, Request::ENDPOINT_CURRENT);
  {
    Request r = paper();
    r.start = r.end = Request::ENDPOINT_FIXED;
    r.start_point = point(200, -100, 0);
    r.end_point = point(1800, -100, 0);
    r.mode = "ao";
    r.overrides = {"altitude_m: 120", "horizon_s: 60", "slot_s: 1", "max_speed_mps: 40", "source_power_dbm: 0",
                   "relay_power_dbm: 5", "ref_snr_db: 70", "bandwidth_hz: 1e6", "clearance_m: 0",
                   "no_fly_zones: [{center: [1000, 300], radius_m: 50}, {vertices: [[400, -400], [600, -400], [500, -250]]}]",
                   "flight_area: {min_x: -500, max_x: 2500, min_y: -800, max_y: 800}", "initial_path.seed: 3",
                   "solver.max_outer_iterations: 5", "solver.max_inner_iterations: 5", "solver.ipopt_max_iterations: 100",
                   "solver.time_limit_s: 10", "solver.starts: 2"};
    seeds.emplace_back("valid_every_field", r);
  }
  {
    Request r = paper();
    r.eves.push_back(point(500, -80, 0));
    r.eves.push_back(point(1500, 300, 10));
    r.mode = "joint";
    r.header.frame_id = "map";
    seeds.emplace_back("valid_three_eves", r);
  }
  for (const char* mode : {"power", "static", "ferry"}) with(std::string("valid_mode_") + mode, {}, 0, 0, mode);

  with("invalid_nan_slot", {"slot_s: .nan"});
  {
    Request r = paper();
    r.alice.x = inf;
    r.eves[0].y = nan;
    seeds.emplace_back("invalid_inf_alice", r);
  }
  with("invalid_negative_horizon", {"horizon_s: -5"});
  with("invalid_huge_n", {"slot_s: 1e-6"});  // N = 1e8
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
  with("invalid_endpoint_choice", {}, 9, Request::ENDPOINT_CURRENT);
  {
    Request r = paper();
    r.start = r.end = Request::ENDPOINT_FIXED;
    r.start_point = point(-1e6, 0, 0);
    r.end_point = point(1e6, 0, 0);
    seeds.emplace_back("invalid_unreachable_end", r);
  }
  with("invalid_mode", {}, 0, 0, "warp");
  with("invalid_iteration_caps", {"solver.max_outer_iterations: -1", "solver.ipopt_max_iterations: 2147483648"});
  {
    Request r = paper();
    r.overrides = {"altitude_m: 10"};
    r.eves[0].z = 50;
    seeds.emplace_back("invalid_eve_above_uav", r);
  }
  with("invalid_ranges", {"source_power_dbm: 1e300", "ref_snr_db: -1", "solver.time_limit_s: -1"});
  with("invalid_overrides", {"slot_s=4", "bob: [0, 0, 0]", "solver: {starts: [1", ":", "a..b: 1"});
  {
    Request r = paper();
    r.header.frame_id = "odom";
    seeds.emplace_back("invalid_frame", r);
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
