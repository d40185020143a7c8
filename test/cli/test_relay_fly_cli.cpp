// relay_fly as a user runs it (issue 17 section 4): the outputs, and exit 2 with one line naming
// the flag for every bad argument. Runs the built binary (RELAY_FLY_BINARY) in child processes on
// a small hand-written plan (no planner needed).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/temp_dir.h"

namespace fs = std::filesystem;
using uav_relay_planner_test::read_text;

namespace {

std::string source_path(const std::string& rel) { return std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/" + rel; }

struct FlyRun {
  int exit_code = -1;
  std::string out, err;
};

FlyRun relay_fly(const std::vector<std::string>& args) {
  uav_relay_planner_test::TempDir io("urp_fly_io");
  const fs::path out_path = io.path() / "stdout", err_path = io.path() / "stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(err_path.c_str(), "w", stderr) || !std::freopen(out_path.c_str(), "w", stdout)) ::_exit(127);
    std::vector<char*> argv{const_cast<char*>(RELAY_FLY_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(RELAY_FLY_BINARY, argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  FlyRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  return r;
}

// paper.yaml cut to 5 s (N = 10) with the end 200 m from the start: a plan a vehicle can fly.
const std::vector<std::string> kScene{"--config", source_path("config/paper.yaml"), "--set", "horizon_s=5",
                                      "--set", "end=[400,-100]"};

// N slots on the line from (200,-100) to (400,-100), equal powers (source silent in the last
// slot, relay in the first).
void write_plan(const fs::path& dir, int slots) {
  fs::create_directories(dir);
  std::ofstream f(dir / "plan.csv");
  f << "n,x_m,y_m,source_power_w,relay_power_w\n";
  for (int n = 0; n < slots; ++n)
    f << n + 1 << "," << 200.0 + 200.0 * (n + 1) / (slots + 1) << ",-100," << (n + 1 < slots ? 0.01 : 0.0) << ","
      << (n > 0 ? 0.01 : 0.0) << "\n";
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// Exit 2 and exactly one stderr line starting "relay_fly: error: FLAG: ".
void expect_flag_error(const FlyRun& r, const std::string& flag, const std::string& rule_part = "") {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("relay_fly: error: " + flag + ": ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  if (!rule_part.empty()) {
    EXPECT_NE(r.err.find(rule_part), std::string::npos) << r.err;
  }
}

class RelayFlyCli : public ::testing::Test {
 protected:
  void SetUp() override { write_plan(tmp_.path() / "plan", 10); }
  std::string plan_dir() const { return (tmp_.path() / "plan").string(); }
  std::string out_dir(const std::string& name) const { return (tmp_.path() / name).string(); }
  uav_relay_planner_test::TempDir tmp_{"urp_fly"};
};

}  // namespace

TEST_F(RelayFlyCli, FliesAndWritesFlownCsvAndFlightJson) {
  const FlyRun r = relay_fly(with(kScene, {"--plan", plan_dir(), "--wind-mps", "3,-1", "--gust-mps", "1", "--seed", "4",
                                        "--noise-m", "0.1", "--out", out_dir("out")}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("realized"), std::string::npos) << r.out;
  const std::string csv = read_text(fs::path(out_dir("out")) / "flown.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,x_m,y_m,z_m,vx_mps,vy_mps,tracking_error_m");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 500);  // 100 Hz over 6 s
  const std::string json = read_text(fs::path(out_dir("out")) / "flight.json");
  for (const char* key : {"planned_secrecy_bits_per_hz", "realized_secrecy_bits_per_hz", "realized_ratio",
                          "max_tracking_error_m", "mean_tracking_error_m", "worst_commanded_accel_mps2", "wind_mps",
                          "gust_mps", "seed"})
    EXPECT_NE(json.find(std::string("\"") + key + "\": "), std::string::npos) << key;
  EXPECT_NE(json.find("\"seed\": 4"), std::string::npos) << json;
  EXPECT_NE(json.find("\"wind_mps\": [3, -1]"), std::string::npos) << json;
  // Nothing left over from the atomic writes.
  for (const auto& e : fs::directory_iterator(out_dir("out")))
    EXPECT_TRUE(e.path().filename() == "flown.csv" || e.path().filename() == "flight.json") << e.path();
}

TEST_F(RelayFlyCli, SameSeedSameFilesOtherSeedOthers) {
  const auto args = with(kScene, {"--plan", plan_dir(), "--wind-mps", "5,0", "--gust-mps", "2"});
  ASSERT_EQ(relay_fly(with(args, {"--seed", "1", "--out", out_dir("a")})).exit_code, 0);
  ASSERT_EQ(relay_fly(with(args, {"--seed", "1", "--out", out_dir("b")})).exit_code, 0);
  ASSERT_EQ(relay_fly(with(args, {"--seed", "2", "--out", out_dir("c")})).exit_code, 0);
  const auto flown = [&](const std::string& d) { return read_text(fs::path(out_dir(d)) / "flown.csv"); };
  EXPECT_EQ(flown("a"), flown("b"));
  EXPECT_NE(flown("a"), flown("c"));
}

TEST_F(RelayFlyCli, BadArgumentsExit2NamingTheFlag) {
  const auto base = with(kScene, {"--plan", plan_dir()});
  expect_flag_error(relay_fly(with(base, {"--bogus", "1"})), "--bogus", "unknown flag");
  expect_flag_error(relay_fly(with(base, {"--seed"})), "--seed", "needs a value");
  expect_flag_error(relay_fly(with(base, {"--seed", "-3"})), "--seed");
  expect_flag_error(relay_fly(with(base, {"--seed", "x"})), "--seed");
  expect_flag_error(relay_fly(with(base, {"--gust-mps", "abc"})), "--gust-mps", "number");
  expect_flag_error(relay_fly(with(base, {"--gust-mps", "-1"})), "--gust-mps", ">= 0");
  expect_flag_error(relay_fly(with(base, {"--noise-m", "-0.5"})), "--noise-m", ">= 0");
  expect_flag_error(relay_fly(with(base, {"--wind-mps", "5"})), "--wind-mps", "VX,VY");
  expect_flag_error(relay_fly(with(base, {"--wind-mps", "5,y"})), "--wind-mps", "number");
  expect_flag_error(relay_fly(with(base, {"--wind-mps", "nan,0"})), "--wind-mps");
  expect_flag_error(relay_fly(with(kScene, {})), "--plan", "required");
  expect_flag_error(relay_fly({"--plan", plan_dir()}), "--config", "required");
  expect_flag_error(relay_fly(with(kScene, {"--plan", out_dir("nowhere")})), "--plan", "plan.csv");
  expect_flag_error(relay_fly({"--config", source_path("config/no_such.yaml"), "--plan", plan_dir()}), "--config");
  // The plan's N (10) against a scenario of N = 12.
  expect_flag_error(relay_fly(with(base, {"--set", "horizon_s=6"})), "--plan", "10 slots");
  // --out naming a file.
  const fs::path file = fs::path(out_dir("a_file"));
  std::ofstream(file) << "x";
  expect_flag_error(relay_fly(with(base, {"--out", file.string()})), "--out", "not a directory");
}
