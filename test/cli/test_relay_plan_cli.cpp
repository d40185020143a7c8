// relay_plan as a user runs it (issue 14 items 2, 3, 5, 9, 10): exit codes, signals, messages and
// what is left in --out. Runs the built binary (RELAY_PLAN_BINARY) in child processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "../support/temp_dir.h"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

std::string source_path(const std::string& rel) { return std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/" + rel; }

using uav_relay_planner_test::read_text;

struct TempDir : uav_relay_planner_test::TempDir {
  TempDir() : uav_relay_planner_test::TempDir("urp_cli") {}
};

struct CliRun {
  int exit_code = -1;  // the exit status, or -signal when a signal killed it
  std::string err;
  double wall_s = 0.0;
};

// Runs relay_plan with `args`; sends SIGINT after `sigint_after_s` when >= 0. Kills it after 120 s.
CliRun relay_plan(const std::vector<std::string>& args, double sigint_after_s = -1.0) {
  TempDir io;
  const fs::path err_path = io.path() / "stderr";
  const auto began = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    if (!err || !out) ::_exit(127);
    std::vector<char*> argv{const_cast<char*>(RELAY_PLAN_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(RELAY_PLAN_BINARY, argv.data());
    ::_exit(127);
  }
  CliRun r;
  bool sent = sigint_after_s < 0.0;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    const double t = std::chrono::duration<double>(Clock::now() - began).count();
    if (!sent && t >= sigint_after_s) {
      ::kill(pid, SIGINT);
      sent = true;
    }
    if (t > 120.0) ::kill(pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - began).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  r.err = read_text(err_path);
  return r;
}

// The files of a finished run, by name.
std::vector<std::pair<std::string, std::string>> snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& e : fs::directory_iterator(dir)) files.emplace_back(e.path().filename().string(), read_text(e.path()));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

// SIGINT mid-solve used to exit 0 ("cancelled") and replace a converged plan with the partial one.
TEST(RelayPlanCli, SigintMidSolveExits130AndLeavesTheConvergedPlan) {
  TempDir tmp;
  const std::string out = (tmp.path() / "out").string();
  const CliRun good = relay_plan({"--config", source_path("config/paper.yaml"), "--out", out, "--quiet"});
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const auto before = snapshot(out);
  ASSERT_EQ(before.size(), 4u);  // plan, history, summary, reference

  // N = 3200 solves for several seconds; the first AO iterate exists after about a second.
  const CliRun cut = relay_plan({"--config", source_path("config/paper.yaml"), "--out", out, "--mode", "ao", "--set", "slot_s=0.03125"}, 1.5);
  EXPECT_EQ(cut.exit_code, 130) << cut.err;
  EXPECT_NE(cut.err.find("interrupted"), std::string::npos) << cut.err;
  EXPECT_EQ(snapshot(out), before) << "an interrupted run changed the converged plan's files";
}

// SIGINT before any feasible iterate (here: while OMPL plans) used to exit 1 and replace the old
// successful plan with an infeasible one; and it took 17 s to act.
TEST(RelayPlanCli, SigintDuringOmplActsAtOnceAndLeavesTheOutputs) {
  TempDir tmp;
  const std::string out = (tmp.path() / "out").string();
  const CliRun good = relay_plan({"--config", source_path("config/paper.yaml"), "--out", out, "--quiet"});
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const auto before = snapshot(out);
  const CliRun cut = relay_plan({"--config", source_path("config/paper_obstacles.yaml"), "--out", out, "--quiet", "--mode", "ao", "--set",
                              "initial_path.max_iterations=10000000", "--set", "initial_path.time_budget_s=60"},
                             0.5);
  EXPECT_EQ(cut.exit_code, 130) << cut.err;
  EXPECT_LT(cut.wall_s, 10.0) << "SIGINT was not honoured while OMPL planned";
  EXPECT_EQ(snapshot(out), before);
}

TEST(RelayPlanCli, TheTimeLimitCoversOmplAndSolveTimeCountsIt) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const CliRun r = relay_plan({"--config", source_path("config/paper_obstacles.yaml"), "--out", out.string(), "--quiet", "--mode", "ao",
                            "--set", "initial_path.max_iterations=10000000", "--set", "initial_path.time_budget_s=60",
                            "--set", "solver.time_limit_s=1"});
  EXPECT_LT(r.wall_s, 10.0) << r.err;
  const std::string summary = read_text(out / "summary.json");
  // The 1 s go to OMPL; its path with equal power is not yet feasible, so the status is
  // "infeasible" (exit 1), and the message says why the run stopped.
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(summary.find("\"message\": \"time limit reached"), std::string::npos) << summary;
  const size_t at = summary.find("\"solve_time_s\": ");
  ASSERT_NE(at, std::string::npos) << summary;
  EXPECT_GE(std::stod(summary.substr(at + 16)), 1.0) << summary;
}

TEST(RelayPlanCli, UsageErrorsAreOneLinePointingToHelp) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--bogus"}, {"--config"}, {}}) {
    const CliRun r = relay_plan(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("see relay_plan --help"), std::string::npos) << r.err;
  }
}

TEST(RelayPlanCli, BadInputExits2NamingTheField) {
  TempDir tmp;
  const fs::path no_bob = tmp.path() / "no_bob.yaml";
  { std::ofstream(no_bob) << "alice: [0, 0, 0]\neves: [[1000, 100, 0]]\n"; }
  const std::string paper = source_path("config/paper.yaml");
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--config", no_bob.string()}, no_bob.string() + ": bob: required key missing"},
      {{"--config", paper, "--set", "alice=[1e200,0,0]", "--set", "start=null", "--set", "end=null"},
       "relay_plan: error: --set alice: every coordinate"},
      {{"--config", paper, "--set", "solver.time_limit_s=x"}, "relay_plan: error: --set solver.time_limit_s: must be"},
      {{"--config", paper, "--set", "altitude_m=1e-300"}, "--set altitude_m: must be at least 1 m above"},
  };
  for (const auto& [args, expected] : cases) {
    const CliRun r = relay_plan(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

// static and ferry ignore the endpoints, so a start inside a zone is no reason to refuse them.
TEST(RelayPlanCli, StaticAndFerryAcceptAStartInsideAZone) {
  const std::string zones = source_path("config/paper_obstacles.yaml");
  const std::vector<std::string> inside = {"--config", zones, "--quiet", "--set", "slot_s=2", "--set",
                                           "no_fly_zones=[{center: [200, -100], radius_m: 50}]"};
  for (const std::string mode : {"static", "ferry"}) {
    std::vector<std::string> args = inside;
    args.insert(args.end(), {"--mode", mode});
    const CliRun r = relay_plan(args);
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << mode << ": exit " << r.exit_code << "\n" << r.err;
  }
  const CliRun ao = relay_plan(inside);
  EXPECT_EQ(ao.exit_code, 2) << ao.err;
  EXPECT_NE(ao.err.find("start: [200, -100] lies inside no_fly_zones[0]"), std::string::npos) << ao.err;
}

TEST(RelayPlanCli, AnOutputDirectoryWithOtherFilesIsRefusedBeforeTheSolve) {
  TempDir tmp;
  { std::ofstream(tmp.path() / "thesis.tex") << "mine"; }
  const CliRun r = relay_plan({"--config", source_path("config/paper.yaml"), "--out", tmp.path().string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("thesis.tex"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(tmp.path() / "thesis.tex"), "mine");
}
