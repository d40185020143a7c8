// relay_plan as a user runs it (issue 14 items 2, 3, 5, 9, 10): exit codes, signals, messages and
// what is left in --out. Runs the built binary (RELAY_PLAN_BINARY) in child processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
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

// Runs `binary` with `args` in `cwd` (empty: this process's); sends SIGINT after `sigint_after_s`
// when >= 0. Kills it after 120 s.
CliRun run_binary(const char* binary, const std::vector<std::string>& args, double sigint_after_s = -1.0,
                  const std::string& cwd = "") {
  TempDir io;
  const fs::path err_path = io.path() / "stderr";
  const auto began = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    if (!err || !out) ::_exit(127);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    // The SIGINT sent below stands for a Ctrl-C at a terminal. A suite started in the background by
    // a non-interactive shell inherits SIGINT ignored, and relay_plan rightly keeps an ignored
    // SIGINT ignored: the child starts as a foreground command would.
    std::signal(SIGINT, SIG_DFL);
    std::vector<char*> argv{const_cast<char*>(binary)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(binary, argv.data());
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

CliRun relay_plan(const std::vector<std::string>& args, double sigint_after_s = -1.0, const std::string& cwd = "") {
  return run_binary(RELAY_PLAN_BINARY, args, sigint_after_s, cwd);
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
  ASSERT_EQ(before.size(), 5u);  // plan, history, summary, reference, scenario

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

namespace {

struct stat stat_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0) ADD_FAILURE() << "cannot stat " << p;
  return st;
}

// A quick plan to write into --out (static mode: no search).
std::vector<std::string> quick_plan(const std::string& out) {
  return {"--config", source_path("config/paper.yaml"), "--out", out, "--quiet", "--mode", "static"};
}

}  // namespace

// Issue 20 item 6: --out replaced the directory itself: a 0700 directory of another owner became
// 0755 root:root, a setgid 2770 group directory lost its group and setgid bit.
TEST(RelayPlanCli, OutKeepsTheDirectorysModeOwnerGroupAndSetgidBit) {
  TempDir tmp;
  const bool root = ::geteuid() == 0;  // only root may give a directory to another owner
  struct Case {
    mode_t mode;
    uid_t uid;
    gid_t gid;
  };
  const Case cases[] = {{0700, root ? 4242u : ::geteuid(), root ? 4243u : ::getegid()},
                        {02770, ::geteuid(), root ? 4244u : ::getegid()},
                        {0751, ::geteuid(), ::getegid()}};
  for (const Case& c : cases) {
    const fs::path out = tmp.path() / ("out" + std::to_string(c.mode));
    fs::create_directory(out);
    ASSERT_EQ(::chown(out.c_str(), c.uid, c.gid), 0);
    ASSERT_EQ(::chmod(out.c_str(), c.mode), 0);
    for (int run = 0; run < 2; ++run) {  // into the empty directory, then over the first run's files
      const CliRun r = relay_plan(quick_plan(out.string()));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const struct stat st = stat_of(out);
      EXPECT_EQ(st.st_mode & 07777, c.mode) << out << " run " << run;
      EXPECT_EQ(st.st_uid, c.uid) << out << " run " << run;
      EXPECT_EQ(st.st_gid, c.gid) << out << " run " << run;
      EXPECT_FALSE(read_text(out / "plan.csv").empty());
    }
  }
  // A fresh directory still gets the umask's mode, and a failed run leaves the old set.
  const fs::path fresh = tmp.path() / "fresh";
  ASSERT_EQ(relay_plan(quick_plan(fresh.string())).exit_code, 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(stat_of(fresh).st_mode & 07777, 0777 & ~mask);
  const auto before = snapshot(fresh);
  std::vector<std::string> bad = quick_plan(fresh.string());
  bad.insert(bad.end(), {"--set", "altitude_m=-1"});
  EXPECT_EQ(relay_plan(bad).exit_code, 2);
  EXPECT_EQ(snapshot(fresh), before);
}

// `--out .` exited 0 and left the shell in the deleted old directory.
TEST(RelayPlanCli, OutThatIsTheWorkingDirectoryIsRefused) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directory(out);
  for (const std::string& given : {std::string("."), out.string(), std::string("../out/")}) {
    const CliRun r = relay_plan(quick_plan(given), -1.0, out.string());
    EXPECT_EQ(r.exit_code, 2) << given << ": " << r.err;
    EXPECT_NE(r.err.find("is the current directory or holds it"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(out));
  EXPECT_EQ(relay_plan(quick_plan("out"), -1.0, tmp.path().string()).exit_code, 0);  // a subdirectory is fine
}

// A dangling-symlink or unwritable --out failed with exit 3, only after the solve.
TEST(RelayPlanCli, ADanglingOrUnwritableOutFailsBeforeTheSolve) {
  TempDir tmp;
  const fs::path link = tmp.path() / "results";
  fs::create_symlink(tmp.path() / "gone" / "x", link);
  // AO at N = 3200 solves for many seconds: an exit within 5 s is before the solve.
  const std::vector<std::string> slow = {"--config", source_path("config/paper.yaml"), "--quiet", "--mode", "ao", "--set", "slot_s=0.03125"};
  std::vector<std::string> args = slow;
  args.insert(args.end(), {"--out", link.string()});
  CliRun r = relay_plan(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("is a symbolic link to"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("which does not exist"), std::string::npos) << r.err;
  EXPECT_LT(r.wall_s, 5.0);
  // /proc refuses new entries to everyone, root included.
  args = slow;
  args.insert(args.end(), {"--out", "/proc/urp_out_test"});
  r = relay_plan(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out: cannot create"), std::string::npos) << r.err;
  EXPECT_LT(r.wall_s, 5.0);
}

// Issue 20 item 7: --config /dev/zero grew to the memory limit, a FIFO named plan.csv blocked
// forever, a plan.csv that is a directory was "empty file".
TEST(RelayPlanCli, InputFilesMustBeBoundedRegularFiles) {
  TempDir tmp;
  const std::string paper = source_path("config/paper.yaml");
  const fs::path plans = tmp.path() / "plans";
  fs::create_directories(plans / "plan.csv");  // a directory named plan.csv
  CliRun r = relay_plan({"--evaluate", plans.string(), "--config", paper});
  ASSERT_EQ(r.exit_code, 2) << r.err;
  ASSERT_NE(r.err.find("plan.csv: is a directory; the plan.csv must be a regular file of at most 64 MiB"), std::string::npos) << r.err;
  const fs::path fifo_dir = tmp.path() / "fifo";
  fs::create_directory(fifo_dir);
  ASSERT_EQ(::mkfifo((fifo_dir / "plan.csv").c_str(), 0600), 0);
  r = relay_plan({"--resume", fifo_dir.string(), "--at", "50", "--config", paper});
  ASSERT_EQ(r.exit_code, 2) << r.err;
  ASSERT_NE(r.err.find("is a FIFO (named pipe)"), std::string::npos) << r.err;
  ASSERT_LT(r.wall_s, 5.0);
  // Last: before the fix this one grew to the memory limit.
  r = relay_plan({"--config", "/dev/zero"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/dev/zero: is a character device; the scenario YAML must be a regular file"), std::string::npos) << r.err;
}

// Issue 20 item 8: --evaluate ignored the first Ctrl-C, and --samples went up to 1e7.
TEST(RelayPlanCli, EvaluateExits130OnTheFirstSigint) {
  TempDir tmp;
  const fs::path plan_dir = tmp.path() / "plan";
  fs::create_directory(plan_dir);
  {  // 20000 hover slots: each Monte Carlo draw evaluates them all
    std::ofstream csv(plan_dir / "plan.csv");
    csv << "x_m,y_m,source_power_w,relay_power_w\n";
    for (int n = 0; n < 20000; ++n) csv << "1000,-300,0.01,0.01\n";
  }
  const std::vector<std::string> args = {"--evaluate", plan_dir.string(), "--config", source_path("config/paper.yaml"),
                                         "--set", "slot_s=0.005", "--set",
                                         "eves=[{position: [1000, 100, 0], uncertainty_radius_m: 50}]", "--samples", "100000"};
  const CliRun r = relay_plan(args, 1.0);
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_LT(r.wall_s, 3.0) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
}

TEST(RelayPlanCli, EvaluateRefusesSamplesOverTheMaximumAndPlanningOptions) {
  TempDir tmp;
  const fs::path plan = tmp.path() / "plan";
  ASSERT_EQ(relay_plan(quick_plan(plan.string())).exit_code, 0);
  const std::vector<std::string> eval = {"--evaluate", plan.string(), "--config", source_path("config/paper.yaml")};
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--samples", "100001"}, "--samples must be an integer in [1, 100000]"},
      {{"--out", (tmp.path() / "x").string()}, "--out does not go with it"},
      {{"--mode", "ao"}, "--mode does not go with it"},
      {{"--save-iterates"}, "--save-iterates does not go with it"},
      {{"--starts", "3"}, "--starts does not go with it"},
  };
  for (const auto& [extra, says] : cases) {
    std::vector<std::string> args = eval;
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = relay_plan(args);
    EXPECT_EQ(r.exit_code, 2) << extra[0] << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "x"));
  std::vector<std::string> ok = eval;
  ok.insert(ok.end(), {"--samples", "100000"});  // the maximum itself
  const CliRun r = relay_plan(ok);  // static ignores the fixed start: infeasible here, exit 1
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
}

// Issue 20 item 12: a duplicated x_m column in --resume reported a reach error.
TEST(RelayPlanCli, ResumeNamesADuplicatedColumn) {
  TempDir tmp;
  const fs::path old = tmp.path() / "old";
  ASSERT_EQ(relay_plan(quick_plan(old.string())).exit_code, 0);
  std::string text = read_text(old / "plan.csv");
  std::string doubled;
  for (size_t at = 0, n = 0; at < text.size(); ++n) {
    const size_t end = text.find('\n', at);
    doubled += text.substr(at, end - at) + (n == 0 ? ",x_m\n" : ",5000\n");
    at = end + 1;
  }
  { std::ofstream(old / "plan.csv") << doubled; }
  const CliRun r = relay_plan({"--resume", old.string(), "--at", "50", "--config", source_path("config/paper.yaml")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("header names the column x_m twice"), std::string::npos) << r.err;
}

// --set solver.bogus.x=1 and --set flight_area.min_x=5 were blamed on the YAML file.
TEST(RelayPlanCli, OverrideErrorsNameTheOverride) {
  const std::string paper = source_path("config/paper.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {"solver.bogus.x=1", "relay_plan: error: --set solver.bogus.x: solver.bogus: unknown key"},
      {"flight_area.min_x=5", "relay_plan: error: --set flight_area.min_x: flight_area.max_x: missing"},
      {"altitude_m=100\n---\n5", "relay_plan: error: --set altitude_m: value '100\n---\n5' holds more than one YAML document"},
  };
  for (const auto& [set, says] : cases) {
    const CliRun r = relay_plan({"--config", paper, "--quiet", "--mode", "static", "--set", set});
    EXPECT_EQ(r.exit_code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
}

// relay_bench --sizes abc read "abc" as 0 slots and reported "got inf".
TEST(RelayBenchCli, BadSizesAreNamed) {
  for (const std::string sizes : {"abc", "100,", "1", "20001", ""}) {
    const CliRun r = run_binary(RELAY_BENCH_BINARY, {"--sizes", sizes});
    EXPECT_EQ(r.exit_code, 2) << sizes << ": " << r.err;
    EXPECT_NE(r.err.find("--sizes: must be an integer in [2, 20000] (got '"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("inf"), std::string::npos) << r.err;
  }
}

// With max_accel_mps2 1 and zones the advice was "shorten slot_s", which does not help (0.25 and
// 0.1 s fail the same); a longer horizon or a higher limit does.
TEST(RelayPlanCli, AnAccelLimitedPathThatDoesNotFitGetsAdviceThatHelps) {
  const CliRun r = relay_plan({"--config", source_path("config/paper_obstacles.yaml"), "--quiet", "--mode", "ao", "--set",
                               "max_accel_mps2=1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const CliRun w = relay_plan({"--config", source_path("config/paper_obstacles.yaml"), "--quiet", "--mode", "ao", "--set",
                               "max_accel_mps2=1", "--out", out.string()});
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("under max_accel_mps2 1 (the UAV slows down at each corner); raise max_accel_mps2 or lengthen horizon_s"),
            std::string::npos) << summary;
  EXPECT_EQ(summary.find("shorten slot_s"), std::string::npos) << summary;
}

// A plan's directory carries its whole scenario: DIR/scenario.yaml, given back as --config with no
// --set at all, plans the same plan again (byte for byte), overrides of several kinds included.
TEST(RelayPlanCli, ScenarioYamlOfAPlanPlansItAgain) {
  TempDir tmp;
  const std::string first = (tmp.path() / "first").string(), again = (tmp.path() / "again").string();
  const CliRun a = relay_plan({"--config", source_path("config/paper_obstacles.yaml"), "--out", first, "--quiet", "--mode", "ao",
                               "--set", "slot_s=2", "--set", "max_accel_mps2=8", "--set", "solver.max_outer_iterations=4",
                               "--set", "clearance_m=20", "--set", "eves=[{position: [1000, 100, 0], uncertainty_radius_m: 30}]",
                               "--set", "vehicle.yaw_policy=face_bob", "--set", "initial_path.seed=9"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const std::string yaml = read_text(fs::path(first) / "scenario.yaml");
  for (const char* key : {"max_accel_mps2: 8", "max_outer_iterations: 4", "clearance_m: 20", "uncertainty_radius_m: 30",
                          "yaw_policy: face_bob", "seed: 9", "slot_s: 2"})
    EXPECT_NE(yaml.find(key), std::string::npos) << "scenario.yaml lacks '" << key << "':\n" << yaml;
  const CliRun b = relay_plan({"--config", first + "/scenario.yaml", "--out", again, "--quiet", "--mode", "ao"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(fs::path(again) / "plan.csv"), read_text(fs::path(first) / "plan.csv"));
  EXPECT_EQ(read_text(fs::path(again) / "scenario.yaml"), yaml);
}
