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

const char* kService = "/uav_relay_planner/plan_relay";
constexpr int kDefaultRequests = 300;  // UAV_RELAY_TORTURE_REQUESTS overrides (longer soak runs)
constexpr double kMemoryMarginMb = 16.0;
constexpr double kLargeRequestMarginMb = 64.0;  // RSS kept after N = 10000 returned (190 MB without malloc_trim)

// The planner_node process of this test (rostest runs everything locally; other planners may run
// on the machine, so it is the one whose ROS_MASTER_URI is ours).
std::string without_slash(std::string uri) {
  while (!uri.empty() && uri.back() == '/') uri.pop_back();
  return uri;
}

// ROS_MASTER_URI in a NUL-separated environment block.
std::string master_of(const std::string& env) {
  const std::string key = "ROS_MASTER_URI=";
  for (std::size_t at = 0; at < env.size();) {
    const std::size_t end = std::min(env.find('\0', at), env.size());
    if (env.compare(at, key.size(), key) == 0) return without_slash(env.substr(at + key.size(), end - at - key.size()));
    at = end + 1;
  }
  return "";
}

int planner_pid() {
  const char* master = std::getenv("ROS_MASTER_URI");
  DIR* proc = opendir("/proc");
  if (!proc) return -1;
  int found = -1;
  while (dirent* e = readdir(proc)) {
    const int pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    std::ifstream in(std::string("/proc/") + e->d_name + "/cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find("planner_node") == std::string::npos || cmd.find("__name:=uav_relay_planner") == std::string::npos)
      continue;
    // Ours, not another planner on this machine: it talks to our master.
    std::ifstream env_in(std::string("/proc/") + e->d_name + "/environ");
    std::string env((std::istreambuf_iterator<char>(env_in)), std::istreambuf_iterator<char>());
    if (master && master_of(env) == without_slash(master)) found = pid;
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

urp::PlanRequest small_valid(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  urp::PlanRequest r;
  r.alice = rb::to_point(0, 0, 0);
  r.bob = rb::to_point(2000, 0, 0);
  r.eves.push_back(rb::to_point(400 + 1200 * u(rng), -300 + 600 * u(rng), 0));
  r.overrides = {rb::override_line("slot_s", u(rng) < 0.5 ? 4.0 : 5.0),  // N = 25 or 20: quick
                 "solver.max_outer_iterations: 5", "solver.time_limit_s: 20"};
  const char* modes[] = {"power", "trajectory", "ao", "static", "ferry"};
  r.mode = modes[std::uniform_int_distribution<int>(0, 4)(rng)];
  return r;
}

urp::NoFlyZone cylinder(double x, double y, double r) { return urp::NoFlyZone::cylinder(urp::Vec2(x, y), r); }

void set(urp::PlanRequest& r, const std::string& key, double value) { r.overrides.push_back(rb::override_line(key, value)); }
void zones(urp::PlanRequest& r, const std::vector<urp::NoFlyZone>& z) { r.overrides.push_back(rb::zones_override(z)); }

// Each mutation turns a valid request into a valid, boundary or invalid one.
std::vector<std::pair<std::string, std::function<void(urp::PlanRequest&, std::mt19937&)>>> mutations() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"valid", [](auto&, auto&) {}},
      {"nan slot", [=](auto& r, auto&) { set(r, "slot_s", nan); }},
      {"inf horizon", [=](auto& r, auto&) { set(r, "horizon_s", inf); }},
      {"-inf speed", [=](auto& r, auto&) { set(r, "max_speed_mps", -inf); }},
      {"nan eve", [=](auto& r, auto&) { r.eves[0].y = nan; }},
      {"negative slot", [](auto& r, auto&) { set(r, "slot_s", -1); }},
      {"negative altitude", [](auto& r, auto&) { set(r, "altitude_m", -100); }},
      {"huge altitude", [](auto& r, auto&) { set(r, "altitude_m", 1e300); }},
      {"huge budget", [](auto& r, auto&) { set(r, "relay_power_dbm", 1e308); }},
      {"tiny budget", [](auto& r, auto&) { set(r, "source_power_dbm", -100); }},
      {"empty eves", [](auto& r, auto&) { r.eves.clear(); }},
      {"17 eves", [](auto& r, auto&) { r.eves.resize(17); }},
      {"coincident nodes", [](auto& r, auto&) {
         r.bob = r.alice;
         r.eves[0] = r.alice;
       }},
      {"eve on bob", [](auto& r, auto&) { r.eves[0] = r.bob; }},
      {"two slots", [](auto& r, auto&) { set(r, "slot_s", 50); }},
      {"one slot", [](auto& r, auto&) { set(r, "slot_s", 80); }},
      {"over the slot cap", [](auto& r, auto&) { set(r, "slot_s", 0.004); }},
      {"endpoints out of reach", [](auto& r, auto&) {
         r.start = r.end = urp::PlanRequest::ENDPOINT_FIXED;
         r.start_point = rb::to_point(-10000, 0, 0);
         r.end_point = rb::to_point(10000, 0, 0);
       }},
      {"free endpoints", [](auto& r, auto&) { r.start = r.end = urp::PlanRequest::ENDPOINT_FREE; }},
      {"unknown endpoint choice", [](auto& r, auto&) { r.start = 200; }},
      {"start current without tf", [](auto& r, auto&) { r.start = urp::PlanRequest::ENDPOINT_CURRENT; }},
      {"malformed override", [](auto& r, auto&) { r.overrides.push_back("slot_s = 4"); }},
      {"override of a request field", [](auto& r, auto&) { r.overrides.push_back("eves: []"); }},
      {"unknown override key", [](auto& r, auto&) { r.overrides.push_back("solver.warp: 9"); }},
      {"unknown mode", [](auto& r, auto&) { r.mode = "warp"; }},
      {"negative cap", [](auto& r, auto&) { set(r, "solver.ipopt_max_iterations", -7); }},
      {"ipopt cap 1", [](auto& r, auto&) { set(r, "solver.ipopt_max_iterations", 1); }},
      {"tiny time limit", [](auto& r, auto&) { set(r, "solver.time_limit_s", 1e-6); }},
      {"overlapping zones", [](auto& r, auto& rng) {
         std::uniform_real_distribution<double> x(500, 1500), y(-300, 300);
         const double cx = x(rng), cy = y(rng);
         zones(r, {cylinder(cx, cy, 120), cylinder(cx + 60, cy + 30, 100)});
         set(r, "clearance_m", 10);
       }},
      {"zone on the start", [](auto& r, auto&) { zones(r, {cylinder(200, -100, 50)}); }},
      {"walled-off end", [](auto& r, auto&) {
         std::vector<urp::NoFlyZone> wall;
         for (int k = 0; k < 12; ++k)
           wall.push_back(cylinder(1800 + 150 * std::cos(k * M_PI / 6), -100 + 150 * std::sin(k * M_PI / 6), 50));
         zones(r, wall);
       }},
      {"zero radius", [](auto& r, auto&) { zones(r, {cylinder(1000, 0, 0)}); }},
      {"nan zone", [=](auto& r, auto&) { zones(r, {cylinder(nan, 0, 10)}); }},
      {"non-convex polygon", [](auto& r, auto&) {
         r.overrides.push_back("no_fly_zones: [{vertices: [[900, -50], [1100, -50], [1000, 0], [1100, 50], [900, 50]]}]");
       }},
      {"polygon zone", [](auto& r, auto&) {
         r.overrides.push_back("no_fly_zones: [{vertices: [[900, 0], [1100, 0], [1000, 150]]}]");
       }},
      {"33 zones", [](auto& r, auto&) {
         std::vector<urp::NoFlyZone> many;
         for (int k = 0; k < 33; ++k) many.push_back(cylinder(5000 + 100 * k, 5000, 10));
         zones(r, many);
       }},
      {"bad zone key", [](auto& r, auto&) { r.overrides.push_back("no_fly_zones: [{centre: [1000, 500], radius_m: 10}]"); }},
      {"flight area excluding the start", [](auto& r, auto&) {
         r.overrides.push_back("flight_area: {min_x: 500, max_x: 2500, min_y: -500, max_y: 500}");
       }},
      {"zero budgets", [](auto& r, auto&) {
         set(r, "source_power_dbm", 0);
         set(r, "relay_power_dbm", 0);
       }},
      {"negative clearance", [](auto& r, auto&) { set(r, "clearance_m", -5); }},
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
    srv.request.request = small_valid(rng);
    muts[m].second(srv.request.request, rng);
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
  good.request.request = small_valid(rng);
  good.request.request.mode = "ao";
  ASSERT_TRUE(client.call(good));
  EXPECT_TRUE(good.response.success) << good.response.message;
}

// Issue 14 item 8: a large solve's memory goes back to the system when the request returns (the
// node calls malloc_trim after every solve; glibc kept hundreds of MB otherwise, no leak involved).
TEST(ServiceTorture, MemoryReturnsAfterALargeRequest) {
  ros::NodeHandle nh;
  ros::ServiceClient client = nh.serviceClient<urp::PlanRelay>(kService);
  ASSERT_TRUE(client.waitForExistence(ros::Duration(60.0)));
  const int pid = planner_pid();
  ASSERT_GT(pid, 0);
  const double before = rss_mb(pid);
  double peak = before;
  for (const double slot_s : {0.02, 0.01}) {  // N = 5000, 10000
    urp::PlanRelay srv;
    std::mt19937 rng(1);
    srv.request.request = small_valid(rng);
    srv.request.request.mode = urp::PlanRequest::MODE_POWER;
    srv.request.request.overrides = {rb::override_line("slot_s", slot_s), "solver.max_outer_iterations: 2",
                                     "solver.time_limit_s: 60"};
    ASSERT_TRUE(client.call(srv));
    EXPECT_TRUE(srv.response.success) << srv.response.message;
    peak = std::max(peak, rss_mb(pid));
  }
  ros::Duration(0.5).sleep();
  const double after = rss_mb(pid);
  std::printf("large requests: planner_node RSS %.1f MB before, %.1f MB after N = 5000 and 10000 (seen up to %.1f MB)\n",
              before, after, peak);
  EXPECT_LE(after, before + kLargeRequestMarginMb)
      << "planner_node kept " << after - before << " MB after the large requests returned";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "service_torture_test");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
