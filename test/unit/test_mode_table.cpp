// The mode table is the one list of modes: every other list is generated from it or checked here.
#include <gtest/gtest.h>

#include "../support/source_files.h"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "uav_relay_planner/modes/mode_table.h"
#include "uav_relay_planner/planner.h"

using namespace uav_relay_planner;

using uav_relay_planner_test::read_source;

TEST(ModeTable, EveryModeHasOneEntryAndARunner) {
  std::set<std::string> names;
  int defaults = 0;
  for (const ModeInfo& m : mode_table()) {
    EXPECT_TRUE(names.insert(m.name).second) << "mode name listed twice: " << m.name;
    EXPECT_NE((m.improve != nullptr), (m.plan != nullptr)) << m.name << ": exactly one runner must be set";
    EXPECT_FALSE(std::string(m.help).empty()) << m.name << ": no help line";
    EXPECT_EQ(parse_plan_mode(m.name), m.mode) << m.name;
    EXPECT_EQ(to_string(m.mode), m.name);
    defaults += m.is_default ? 1 : 0;
  }
  EXPECT_EQ(defaults, 1) << "exactly one mode must be the default";
}

TEST(ModeTable, UnknownModeIsAnInputErrorListingTheTable) {
  try {
    parse_plan_mode("nope");
    FAIL() << "no error for an unknown mode";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mode: unknown plan mode 'nope' (valid: " + mode_names(", ") + ")"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModeTable, ScenarioForModeFreesTheEndpointsExactlyWhereTheTableSaysSo) {
  const Scenario s;  // both endpoints fixed
  for (const ModeInfo& m : mode_table()) {
    const Scenario planned = scenario_for_mode(s, m.mode);
    EXPECT_EQ(!planned.start && !planned.end, m.ignores_endpoints) << m.name;
  }
}

TEST(ModeTable, InterfaceFilesListExactlyTheTablesModes) {
  const std::string expected = mode_names(" | ");
  const std::regex list("modes: ([a-z_]+(?: \\| [a-z_]+)*)");
  for (const char* file : {"msg/RelayPlan.msg", "launch/planner.launch"}) {
    const std::string text = read_source(file);
    ASSERT_FALSE(text.empty()) << file << " not found";
    int lists = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), list); it != std::sregex_iterator(); ++it) {
      ++lists;
      EXPECT_EQ((*it)[1].str(), expected) << file << ": its mode list is stale; the table has " << expected;
    }
    EXPECT_EQ(lists, 1) << file << " must hold one mode list \"modes: " << expected << "\"";
  }
  // PlanRequest.msg (the request of the service and the action goal) names each mode as a constant.
  const std::string request = read_source("msg/PlanRequest.msg");
  ASSERT_FALSE(request.empty()) << "msg/PlanRequest.msg not found";
  const std::regex constant("\\nstring MODE_([A-Z_]+)=([a-z_]*)");
  std::string constants;
  for (auto it = std::sregex_iterator(request.begin(), request.end(), constant); it != std::sregex_iterator(); ++it) {
    if ((*it)[1].str() == "DEFAULT") continue;
    constants += (constants.empty() ? "" : " | ") + (*it)[2].str();
  }
  EXPECT_EQ(constants, expected) << "msg/PlanRequest.msg's MODE_* constants are stale";
  const std::string launch = read_source("launch/planner.launch");
  EXPECT_NE(launch.find("<arg name=\"mode\" default=\"" + to_string(default_plan_mode()) + "\"/>"),
            std::string::npos)
      << "planner.launch's mode argument must default to the table's default mode";
}

TEST(ModeTable, ReadmeTableAndUsageMatchTheTable) {
  const std::string readme = read_source("README.md");
  const std::string begin = "<!-- mode table: begin -->\n", end = "<!-- mode table: end -->";
  const auto b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "README.md has no mode table markers";
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), mode_table_markdown())
      << "README.md's mode table is stale: replace it by the output of relay_plan --list-modes";
  EXPECT_NE(readme.find("[--mode " + mode_names("|") + "]"), std::string::npos)
      << "README.md's relay_plan usage line must list --mode " << mode_names("|");
}
