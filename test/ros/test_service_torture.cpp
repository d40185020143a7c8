// rostest client (service_torture.test): a few hundred seeded random requests to planner_node's
// ~plan, mixing valid, boundary and invalid values. Every answer is either success with a plan
// that passes the evaluator (from the message alone), or failure with a message; the node stays
// up, and its resident memory after the run is within a small margin of that after the first
// hundred requests.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "uav_relay_planner/PlanRelay.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/ros/conversions.h"

namespace urp = uav_relay_planner;
namespace rb = uav_relay_planner::ros_bridge;

namespace {

const char* kService = "/uav_relay_planner/plan";
constexpr int kDefaultRequests = 300;  // UAV_RELAY_TORTURE_REQUESTS overrides (longer soak runs)
constexpr double kMemoryMarginMb = 16.0;

// The planner_node process on this machine (rostest runs everything locally).
int planner_pid() {
  DIR* proc = opendir("/proc");
  if (!proc) return -1;
  int found = -1;
  while (dirent* e = readdir(proc)) {
    const int pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::ifstream in(std::string("/proc/") + e->d_name + "/cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find("planner_node") != std::string::npos && cmd.find("__name:=uav_relay_planner") != std::string::npos)
      found = pid;
  }
  closedir(proc);
  return found;
}

double rss_mb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1.0;
}

urp::PlanRelay::Request small_valid(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  urp::PlanRelay::Request r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(400 + 1200 * u(rng), -300 + 600 * u(rng), 0));
  r.slot_s = u(rng) < 0.5 ? 4.0 : 5.0;  // N = 25 or 20: quick
  const char* modes[] = {"power", "trajectory", "ao", "static", "ferry"};
  r.mode = modes[std::uniform_int_distribution<int>(0, 4)(rng)];
  r.max_outer_iterations = 5;
  r.time_limit_s = 20;
  return r;
}

urp::KeepOutZone cylinder(double x, double y, double r) {
  urp::KeepOutZone z;
  z.type = urp::KeepOutZone::CYLINDER;
  z.center = rb::to_point(x, y, 0);
  z.radius_m = r;
  return z;
}

// Each mutation turns a valid request into a valid, boundary or invalid one.
std::vector<std::pair<std::string, std::function<void(urp::PlanRelay::Request&, std::mt19937&)>>> mutations() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"valid", [](auto&, auto&) {}},
      {"nan slot", [=](auto& r, auto&) { r.slot_s = nan; }},
      {"inf horizon", [=](auto& r, auto&) { r.horizon_s = inf; }},
      {"-inf speed", [=](auto& r, auto&) { r.max_speed_mps = -inf; }},
      {"nan eve", [=](auto& r, auto&) { r.eves[0].y = nan; }},
      {"negative slot", [](auto& r, auto&) { r.slot_s = -1; }},
      {"negative altitude", [](auto& r, auto&) { r.altitude_m = -100; }},
      {"huge altitude", [](auto& r, auto&) { r.altitude_m = 1e300; }},
      {"huge budget", [](auto& r, auto&) { r.relay_power_dbm = 1e308; }},
      {"tiny budget", [](auto& r, auto&) { r.source_power_dbm = -100; }},
      {"empty eves", [](auto& r, auto&) { r.eves.clear(); }},
      {"17 eves", [](auto& r, auto&) { r.eves.resize(17); }},
      {"coincident nodes", [](auto& r, auto&) {
         r.bob = r.alice;
         r.eves[0] = r.alice;
       }},
      {"eve on bob", [](auto& r, auto&) { r.eves[0] = r.bob; }},
      {"two slots", [](auto& r, auto&) { r.slot_s = 50; }},
      {"one slot", [](auto& r, auto&) { r.slot_s = 80; }},
      {"over the slot cap", [](auto& r, auto&) { r.slot_s = 0.004; }},
      {"endpoints out of reach", [](auto& r, auto&) {
         r.fixed_start = r.fixed_end = true;
         r.start = rb::to_point(-10000, 0, 0);
         r.end = rb::to_point(10000, 0, 0);
       }},
      {"free endpoints", [](auto& r, auto&) { r.free_start = r.free_end = true; }},
      {"contradicting flags", [](auto& r, auto&) { r.free_start = r.fixed_start = true; }},
      {"unknown mode", [](auto& r, auto&) { r.mode = "warp"; }},
      {"negative cap", [](auto& r, auto&) { r.ipopt_max_iterations = -7; }},
      {"ipopt cap 1", [](auto& r, auto&) { r.ipopt_max_iterations = 1; }},
      {"tiny time limit", [](auto& r, auto&) { r.time_limit_s = 1e-6; }},
      {"overlapping zones", [](auto& r, auto& rng) {
         std::uniform_real_distribution<double> x(500, 1500), y(-300, 300);
         const double cx = x(rng), cy = y(rng);
         r.no_fly_zones = {cylinder(cx, cy, 120), cylinder(cx + 60, cy + 30, 100)};
         r.clearance_m = 10;
       }},
      {"zone on the start", [](auto& r, auto&) { r.no_fly_zones = {cylinder(200, -100, 50)}; }},
      {"walled-off end", [](auto& r, auto&) {
         for (int k = 0; k < 12; ++k)
           r.no_fly_zones.push_back(cylinder(1800 + 150 * std::cos(k * M_PI / 6), -100 + 150 * std::sin(k * M_PI / 6), 50));
       }},
      {"zero radius", [](auto& r, auto&) { r.no_fly_zones = {cylinder(1000, 0, 0)}; }},
      {"nan zone", [=](auto& r, auto&) { r.no_fly_zones = {cylinder(nan, 0, 10)}; }},
      {"non-convex polygon", [](auto& r, auto&) {
         urp::KeepOutZone z;
         z.type = urp::KeepOutZone::POLYGON;
         z.vertices = {rb::to_point(900, -50, 0), rb::to_point(1100, -50, 0), rb::to_point(1000, 0, 0),
                       rb::to_point(1100, 50, 0), rb::to_point(900, 50, 0)};
         r.no_fly_zones = {z};
       }},
      {"polygon zone", [](auto& r, auto&) {
         urp::KeepOutZone z;
         z.type = urp::KeepOutZone::POLYGON;
         z.vertices = {rb::to_point(900, 0, 0), rb::to_point(1100, 0, 0), rb::to_point(1000, 150, 0)};
         r.no_fly_zones = {z};
       }},
      {"33 zones", [](auto& r, auto&) {
         for (int k = 0; k < 33; ++k) r.no_fly_zones.push_back(cylinder(5000 + 100 * k, 5000, 10));
       }},
      {"bad zone type", [](auto& r, auto&) {
         r.no_fly_zones = {cylinder(1000, 500, 10)};
         r.no_fly_zones[0].type = 9;
       }},
      {"flight area excluding the start", [](auto& r, auto&) {
         r.fixed_flight_area = true;
         r.flight_area_min = rb::to_point(500, -500, 0);
         r.flight_area_max = rb::to_point(2500, 500, 0);
       }},
      {"negative clearance", [](auto& r, auto&) { r.clearance_m = -5; }},
  };
}

}  // namespace

TEST(ServiceTorture, EveryAnswerIsAGoodPlanOrAClearRefusalAndMemoryStaysFlat) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>(kService);
  ASSERT_TRUE(client.waitForExistence(ros::Duration(60.0))) << kService << " did not appear";
  const int pid = planner_pid();
  ASSERT_GT(pid, 0) << "planner_node not found in /proc";

  const char* env = std::getenv("UAV_RELAY_TORTURE_REQUESTS");
  const int kRequests = env ? std::max(101, std::atoi(env)) : kDefaultRequests;
  std::mt19937 rng(6);
  const auto muts = mutations();
  std::map<std::string, std::pair<int, int>> tally;  // mutation -> (successes, failures)
  int successes = 0, failures = 0;
  double rss_after_100 = -1.0;
  for (int i = 0; i < kRequests; ++i) {
    // Every mutation at least once, then at random.
    const size_t m = i < static_cast<int>(muts.size()) ? i : std::uniform_int_distribution<size_t>(0, muts.size() - 1)(rng);
    urp::PlanRelay srv;
    srv.request = small_valid(rng);
    muts[m].second(srv.request, rng);
    ASSERT_TRUE(client.call(srv)) << "request " << i << " (" << muts[m].first << "): the call failed: node down?";
    const auto& res = srv.response;
    if (res.success) {
      ++successes;
      ++tally[muts[m].first].first;
      const urp::Evaluation e = urp::evaluate(rb::scenario_from_msg(res.plan), rb::plan_from_msg(res.plan));
      EXPECT_TRUE(e.feasible) << "request " << i << " (" << muts[m].first << "): success with an infeasible plan, "
                              << e.violations.worst() << " " << e.max_violation;
      EXPECT_EQ(e.no_fly_violation_m, 0.0) << "request " << i << " (" << muts[m].first << ")";
      EXPECT_TRUE(res.plan.feasible) << "request " << i;
    } else {
      ++failures;
      ++tally[muts[m].first].second;
      EXPECT_FALSE(res.message.empty()) << "request " << i << " (" << muts[m].first << "): failure without a message";
    }
    if (i + 1 == 100) rss_after_100 = rss_mb(pid);
    if ((i + 1) % 100 == 0) std::printf("torture: after %d requests planner_node RSS %.1f MB\n", i + 1, rss_mb(pid));
  }
  const double rss_end = rss_mb(pid);
  std::ostringstream summary;
  for (const auto& [name, counts] : tally) summary << "  " << name << ": " << counts.first << " ok, " << counts.second << " refused\n";
  std::printf("torture: %d requests, %d success, %d refused; planner_node RSS %.1f MB after 100, %.1f MB after %d\n%s",
              kRequests, successes, failures, rss_after_100, rss_end, kRequests, summary.str().c_str());
  EXPECT_GT(successes, 50);
  EXPECT_GT(failures, 50);
  EXPECT_LE(rss_end, rss_after_100 + kMemoryMarginMb) << "planner_node memory grew from " << rss_after_100 << " MB to "
                                                     << rss_end << " MB";
  // Still up, still right.
  urp::PlanRelay good;
  good.request = small_valid(rng);
  good.request.mode = "ao";
  ASSERT_TRUE(client.call(good));
  EXPECT_TRUE(good.response.success) << good.response.message;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "service_torture_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
