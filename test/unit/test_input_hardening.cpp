// Issue 20 items 7 and 12: input files are bounded regular files, and the messages about a plan.csv,
// a --set override and a splice name what the user wrote.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "../support/temp_dir.h"
#include "uav_relay_planner/evaluator.h"
#include "uav_relay_planner/io/bounded_read.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/starts/initial_plan.h"

namespace uav_relay_planner {
namespace {

const std::string kPaper = std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/paper.yaml";

// The InputError's message, or "" when none was thrown.
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(BoundedRead, RefusesDirectoriesFifosDevicesAndOversizedFilesNamingTheRule) {
  uav_relay_planner_test::TempDir tmp;
  const std::string fifo = (tmp.path() / "plan.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto began = std::chrono::steady_clock::now();
  EXPECT_NE(error_of([&] { read_regular_file(fifo, "plan.csv"); }).find("is a FIFO (named pipe); the plan.csv must be a regular file of at most 64 MiB"),
            std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(), 1.0);  // no wait for a writer
  EXPECT_NE(error_of([&] { read_regular_file(tmp.path().string(), "plan.csv"); }).find("is a directory"), std::string::npos);
  EXPECT_NE(error_of([&] { read_regular_file("/dev/zero", "scenario YAML"); }).find("/dev/zero: is a character device"),
            std::string::npos);
  // One byte over the limit (a sparse file: no disk used).
  const std::string big = (tmp.path() / "big.yaml").string();
  { std::ofstream(big) << ""; }
  ASSERT_EQ(::truncate(big.c_str(), static_cast<off_t>(kMaxInputFileBytes) + 1), 0);
  EXPECT_NE(error_of([&] { read_regular_file(big, "scenario YAML"); }).find("holds 67108865 bytes; the scenario YAML must be"),
            std::string::npos);
  ASSERT_EQ(::truncate(big.c_str(), static_cast<off_t>(kMaxInputFileBytes)), 0);
  EXPECT_EQ(read_regular_file(big, "scenario YAML").size(), kMaxInputFileBytes);  // the limit itself is allowed
}

// The tools read through read_regular_file: a FIFO named plan.csv used to block forever, a
// directory was "empty file", /dev/zero grew to the memory limit.
TEST(BoundedRead, PlanCsvAndScenarioFilesUseIt) {
  uav_relay_planner_test::TempDir tmp;
  const std::string dir_plan = (tmp.path() / "plan.csv").string();
  std::filesystem::create_directory(dir_plan);
  // ASSERT: before the fix the cases below block (FIFO) or grow to the memory limit (/dev/zero).
  ASSERT_NE(error_of([&] { read_plan_csv_file(dir_plan); }).find("plan.csv: is a directory; the plan.csv must be a regular file"),
            std::string::npos);
  const std::string fifo = (tmp.path() / "fifo.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { read_plan_csv_file(fifo); }).find("is a FIFO"), std::string::npos);
  Scenario s;
  PlannerOptions o;
  EXPECT_NE(error_of([&] { load_scenario_file(fifo, s, o); }).find("is a FIFO (named pipe); the scenario YAML must be"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_scenario_file("/dev/zero", s, o); }).find("is a character device"), std::string::npos);
}

TEST(PlanCsvHardening, ABlankLineFloodIsRefusedAndADuplicatedColumnNamed) {
  std::string text = "x_m,y_m,source_power_w,relay_power_w\n";
  for (int n = 0; n < 50; ++n) text += "1,2,0.01,0.01\n";
  EXPECT_EQ(parse_plan_csv(text + std::string(kMaxPlanCsvBlankLines, '\n')).slots(), 50);
  EXPECT_NE(error_of([&] { parse_plan_csv(text + std::string(kMaxPlanCsvBlankLines + 1, '\n')); })
                .find("line 1052: more than 1000 blank lines"),
            std::string::npos);
  // A duplicated x_m used to take the last one silently (and --resume then reported a reach error).
  const std::string dup = "x_m,y_m,source_power_w,relay_power_w,x_m\n1,2,0.01,0.01,5000\n";
  EXPECT_NE(error_of([&] { parse_plan_csv(dup); }).find("plan.csv: header names the column x_m twice (columns 1 and 5)"),
            std::string::npos);
}

TEST(OverrideMessages, AKeyAnOverrideCreatedIsBlamedOnTheOverride) {
  Scenario s;
  PlannerOptions o;
  // The file's solver mapping has no bogus key: the override made it.
  EXPECT_EQ(error_of([&] { load_scenario_file(kPaper, s, o, {"solver.bogus.x=1"}); }).rfind("--set solver.bogus.x: solver.bogus: unknown key", 0),
            0u);
  // The file has no flight_area: the override made one with only min_x.
  EXPECT_EQ(error_of([&] { load_scenario_file(kPaper, s, o, {"flight_area.min_x=5"}); })
                .rfind("--set flight_area.min_x: flight_area.max_x: missing", 0),
            0u);
  // A file error stays the file's.
  EXPECT_EQ(error_of([&] { load_scenario_string("alice: [0, 0, 0]\nbob: [1, 0, 0]\neves: [[1, 1, 0]]\nsolver: {bogus: 1}\n", s, o,
                                                {"solver.max_outer_iterations=3"}); })
                .rfind("solver.bogus: unknown key", 0),
            0u);
}

TEST(OverrideMessages, AValueHoldingASecondYamlDocumentIsRefused) {
  Scenario s;
  PlannerOptions o;
  EXPECT_NE(error_of([&] { load_scenario_file(kPaper, s, o, {"altitude_m=100\n---\n5"}); })
                .find("--set altitude_m: value '100\n---\n5' holds more than one YAML document"),
            std::string::npos);
  EXPECT_NE(error_of([&] { load_scenario_file(kPaper, s, o, {"eves=[[1000, 100, 0]]\n--- [[0, 0, 0]]"}); }).find("more than one YAML document"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { load_scenario_file(kPaper, s, o, {"altitude_m=120"}); }), "");
  EXPECT_EQ(s.altitude_m, 120.0);
}

// The --at range was said to be [2, 96] for N = 50 slots of 2 s, but 97.9 s (48 kept) was accepted.
TEST(SpliceMessages, TheAtRangeIsTheOneAccepted) {
  PlannerOptions o;
  Scenario s;
  load_scenario_file(kPaper, s, o, {"slot_s=2"});
  ASSERT_EQ(s.slots(), 50);
  EXPECT_EQ(kept_slots_at(s, 97.9, "--at"), 48);
  EXPECT_EQ(kept_slots_at(s, 2.0, "--at"), 1);
  const std::string too_late = error_of([&] { kept_slots_at(s, 98.0, "--at"); });
  EXPECT_NE(too_late.find("lie in [2, 98) s for N = 50"), std::string::npos) << too_late;
  EXPECT_NE(error_of([&] { kept_slots_at(s, 1.9, "--at"); }).find("[2, 98)"), std::string::npos);
}

// A zone over the UAV's point at the splice was "start: ... lies inside", and a kept slot that
// broke the budget or the speed named initial_state.* keys no file has.
TEST(SpliceMessages, NameTheSpliceAndTheKeptSlotsNotInternalKeys) {
  PlannerOptions o;
  Scenario mission;
  load_scenario_file(kPaper, mission, o, {"slot_s=2"});
  const Plan old = straight_line_trajectory(mission);
  const int kept = 10;
  const Vec2 at = old.position(kept - 1);
  Scenario zoned = mission;
  zoned.no_fly_zones.push_back(NoFlyZone::cylinder(at, 30.0));
  const std::string inside = error_of([&] { replan(zoned, old, kept, o, PlanMode::kAlternating); });
  EXPECT_EQ(inside.rfind("the splice at t = 20 s (after slot 10): the UAV is at slot 10's point", 0), 0u) << inside;
  EXPECT_NE(inside.find("lies inside no_fly_zones[0]"), std::string::npos) << inside;

  Plan hot = old;
  for (int n = 0; n < kept; ++n) hot.source_power_w[n] = 100.0;  // far over the 10 dBm budget
  const std::string budget = error_of([&] { replan(mission, hot, kept, o, PlanMode::kAlternating); });
  EXPECT_EQ(budget.rfind("the splice at t = 20 s (after slot 10): source_power_w of the kept slots 1..10 of the old plan: the slots flown spent", 0), 0u)
      << budget;
  EXPECT_NE(budget.find("(carried state initial_state.source_energy_j)"), std::string::npos) << budget;

  Plan fast = old;
  fast.x_m[kept - 1] += 500.0;  // the last kept move far over max_speed_mps
  const std::string speed = error_of([&] { replan(mission, fast, kept, o, PlanMode::kAlternating); });
  EXPECT_EQ(speed.rfind("the splice at t = 20 s (after slot 10): the last kept move (x_m, y_m of slots 9 and 10): speed", 0), 0u)
      << speed;
}

// best's resume cut by the time limit reported "converged" (the kept plan's status).
TEST(SpliceMessages, AResumeCutByTheTimeLimitDoesNotClaimConverged) {
  PlannerOptions o;
  Scenario mission;
  load_scenario_file(kPaper, mission, o, {"slot_s=2"});
  const SolveResult first = plan_relay(mission, o, PlanMode::kAlternating);
  ASSERT_TRUE(first.success()) << first.message;
  mission.eves[0] = Vec3(1200.0, -150.0, 0.0);  // a new picture: the search has work to do
  PlannerOptions limited = o;
  limited.time_limit_s = 0.05;
  const ReplanResult r = replan(mission, first.plan, 10, limited, PlanMode::kBest);
  EXPECT_NE(r.mission.status, SolveStatus::kConverged) << r.mission.message;
  EXPECT_NE(r.mission.message.find("time limit reached"), std::string::npos) << r.mission.message;
}

}  // namespace
}  // namespace uav_relay_planner
