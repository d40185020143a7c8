// Scenario YAML loading, validation rules, overrides and output writing. Core library only.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "../support/temp_dir.h"

namespace urp = uav_relay_planner;
namespace fs = std::filesystem;

namespace {

std::string source_path(const std::string& rel) { return std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/" + rel; }

// The required scene keys (the paper's nodes), for documents about something else.
const char* const kScene[][2] = {{"alice", "[0, 0, 0]"}, {"bob", "[2000, 0, 0]"}, {"eves", "[[1000, 100, 0]]"}};

// `yaml` with each scene key it does not set (at the top level) prepended; a top-level list is
// left as it is.
std::string with_scene(const std::string& yaml) {
  if (yaml.rfind("- ", 0) == 0) return yaml;
  std::string out;
  for (const auto& kv : kScene) {
    const std::string key = std::string(kv[0]) + ":";
    if (yaml.rfind(key, 0) != 0 && yaml.find("\n" + key) == std::string::npos) out += key + " " + kv[1] + "\n";
  }
  return out + yaml;
}

// Loads a YAML string (with_scene) onto the defaults; returns the InputError message ("" if it loaded).
std::string load_error(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  urp::Scenario s;
  urp::PlannerOptions o;
  try {
    urp::load_scenario_string(with_scene(yaml), s, o, overrides);
  } catch (const urp::InputError& e) {
    return e.what();
  }
  return "";
}

using uav_relay_planner_test::read_text;
using uav_relay_planner_test::TempDir;

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

std::vector<std::string> dir_entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The paper scenario
// ---------------------------------------------------------------------------------------------

TEST(ScenarioIo, PaperYamlLoadsThePaperValues) {
  urp::Scenario s;
  s.horizon_s = 1.0;  // make sure the file, not the defaults, sets these
  s.eves.clear();
  urp::PlannerOptions o;
  o.max_outer_iterations = 1;
  urp::load_scenario_file(source_path("config/paper.yaml"), s, o);

  EXPECT_EQ(s.alice, urp::Vec3(0, 0, 0));
  EXPECT_EQ(s.bob, urp::Vec3(2000, 0, 0));
  ASSERT_EQ(s.eves.size(), 1u);
  EXPECT_EQ(s.eves[0], urp::Vec3(1000, 100, 0));
  EXPECT_DOUBLE_EQ(s.altitude_m, 100.0);
  EXPECT_DOUBLE_EQ(s.horizon_s, 100.0);
  EXPECT_DOUBLE_EQ(s.slot_s, 0.5);
  EXPECT_DOUBLE_EQ(s.max_speed_mps, 50.0);
  ASSERT_TRUE(s.start.has_value());
  ASSERT_TRUE(s.end.has_value());
  EXPECT_EQ(*s.start, urp::Vec2(200, -100));
  EXPECT_EQ(*s.end, urp::Vec2(1800, -100));
  EXPECT_DOUBLE_EQ(s.source_power_dbm, 10.0);
  EXPECT_DOUBLE_EQ(s.relay_power_dbm, 10.0);
  EXPECT_DOUBLE_EQ(s.ref_snr_db, 80.0);
  ASSERT_TRUE(s.bandwidth_hz.has_value());
  EXPECT_DOUBLE_EQ(*s.bandwidth_hz, 20e6);
  EXPECT_EQ(s.slots(), 200);
  EXPECT_DOUBLE_EQ(s.step_m(), 25.0);

  // The solver block holds the defaults.
  const urp::PlannerOptions d;
  EXPECT_EQ(o.max_outer_iterations, d.max_outer_iterations);
  EXPECT_EQ(o.max_inner_iterations, d.max_inner_iterations);
  EXPECT_EQ(o.inner_iterations_per_outer, d.inner_iterations_per_outer);
  EXPECT_DOUBLE_EQ(o.relative_tolerance, d.relative_tolerance);
  EXPECT_EQ(o.ipopt_max_iterations, d.ipopt_max_iterations);
  EXPECT_DOUBLE_EQ(o.ipopt_tolerance, d.ipopt_tolerance);
  EXPECT_EQ(o.ipopt_print_level, d.ipopt_print_level);
  EXPECT_DOUBLE_EQ(o.time_limit_s, d.time_limit_s);
  EXPECT_EQ(o.verbose, d.verbose);
}

TEST(ScenarioIo, PaperYamlEqualsTheBuiltInDefaults) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(source_path("config/paper.yaml"), s, o);
  const urp::Scenario d;
  EXPECT_EQ(s.alice, d.alice);
  EXPECT_EQ(s.bob, d.bob);
  EXPECT_EQ(s.eves, d.eves);
  EXPECT_EQ(*s.start, *d.start);
  EXPECT_EQ(*s.end, *d.end);
  EXPECT_EQ(s.slots(), d.slots());
}

TEST(ScenarioIo, PaperFreeYamlHasFreeEndpoints) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(source_path("config/paper_free.yaml"), s, o);
  EXPECT_FALSE(s.start.has_value());
  EXPECT_FALSE(s.end.has_value());
  EXPECT_EQ(s.slots(), 200);
  EXPECT_EQ(s.bob, urp::Vec3(2000, 0, 0));
}

TEST(ScenarioIo, TheSceneAloneKeepsDefaultsWithFreeEndpoints) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string(with_scene(""), s, o);
  EXPECT_EQ(s.slots(), 200);
  EXPECT_EQ(s.eves, urp::Scenario{}.eves);
  EXPECT_FALSE(s.start.has_value());  // an omitted endpoint is free
  EXPECT_FALSE(s.end.has_value());
  urp::load_scenario_string(with_scene("start: [200, -100]"), s, o);
  EXPECT_TRUE(s.start.has_value());
  EXPECT_FALSE(s.end.has_value());
  urp::load_scenario_string(with_scene("# only a comment\n"), s, o);
  EXPECT_EQ(s.slots(), 200);
  EXPECT_FALSE(s.bandwidth_hz.has_value());
}

// Issue 14 item 9: a secrecy plan against a default Bob or a phantom eve is a silent wrong
// answer, so every scenario names alice, bob and eves; the error names the missing key.
TEST(ScenarioIo, TheSceneIsNeverDefaulted) {
  const std::pair<std::string, std::string> cases[] = {
      {"", "alice: required"},
      {"# only a comment\n", "alice: required"},
      {"alice: [0, 0, 0]\neves: [[1000, 100, 0]]", "bob: required"},
      {"alice: [0, 0, 0]\nbob: [2000, 0, 0]", "eves: required"},
      {"bob: [2000, 0, 0]\neves: [[1000, 100, 0]]\nslot_s: 4", "alice: required"},
  };
  for (const auto& [yaml, expected] : cases) {
    urp::Scenario s;
    urp::PlannerOptions o;
    try {
      urp::load_scenario_string(yaml, s, o);
      ADD_FAILURE() << "accepted a scenario without its scene: " << yaml;
    } catch (const urp::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << yaml << " -> " << e.what();
    }
  }
  // eves: [] is refused (this is a secrecy planner), naming eves.
  EXPECT_NE(load_error("eves: []").find("eves: must list between 1 and"), std::string::npos);
  // An override can supply a missing key.
  urp::Scenario s;
  urp::PlannerOptions o;
  EXPECT_NO_THROW(urp::load_scenario_string("alice: [0, 0, 0]\nbob: [2000, 0, 0]", s, o, {"eves=[[1000, 100, 0]]"}));
}

TEST(ScenarioIo, ModelHelpers) {
  urp::Scenario s;
  EXPECT_NEAR(urp::dbm_to_w(10.0), 0.01, 1e-15);
  EXPECT_NEAR(urp::dbm_to_w(30.0), 1.0, 1e-15);
  EXPECT_NEAR(s.ref_snr(), 1e8, 1e-4);
  EXPECT_NEAR(s.source_budget_w(), 0.01, 1e-15);
  EXPECT_NEAR(s.relay_budget_w(), 0.01, 1e-15);
  s.horizon_s = 1.0;
  s.slot_s = 0.4;  // 2.5 rounds to 3
  EXPECT_EQ(s.slots(), 3);
  EXPECT_NO_THROW(urp::validate(urp::Scenario{}));
  EXPECT_NO_THROW(urp::validate(urp::PlannerOptions{}));
}

TEST(ScenarioIo, HoverPlan) {
  const urp::Plan p = urp::hover_plan(4, urp::Vec2(3.0, -2.0));
  ASSERT_EQ(p.slots(), 4);
  for (int n = 0; n < 4; ++n) {
    EXPECT_EQ(p.position(n), urp::Vec2(3.0, -2.0));
    EXPECT_EQ(p.source_power_w[n], 0.0);
    EXPECT_EQ(p.relay_power_w[n], 0.0);
  }
}

TEST(ScenarioIo, PlanModeNames) {
  for (auto m : {urp::PlanMode::kAlternating, urp::PlanMode::kTrajectory, urp::PlanMode::kPower, urp::PlanMode::kStatic,
                 urp::PlanMode::kFerry, urp::PlanMode::kJoint}) {
    EXPECT_EQ(urp::parse_plan_mode(urp::to_string(m)), m);
  }
  EXPECT_EQ(urp::to_string(urp::PlanMode::kAlternating), "ao");
  EXPECT_EQ(urp::to_string(urp::PlanMode::kTrajectory), "trajectory");
  EXPECT_EQ(urp::to_string(urp::PlanMode::kPower), "power");
  try {
    urp::parse_plan_mode("warp");
    FAIL() << "no error";
  } catch (const urp::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mode"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ao, trajectory, power, static, ferry, joint"), std::string::npos) << msg;
  }
}

// ---------------------------------------------------------------------------------------------
// Every bad-input rule: an InputError whose one-line message names the field
// ---------------------------------------------------------------------------------------------

struct BadCase {
  std::string yaml;
  std::vector<std::string> expect;  // substrings of the message
};

TEST(ScenarioIo, EveryBadInputRuleNamesTheField) {
  std::string too_many_eves = "eves: [";
  for (int k = 0; k <= urp::kMaxEves; ++k) too_many_eves += std::string(k ? "," : "") + "[1000, 100, 0]";
  too_many_eves += "]";

  const std::vector<BadCase> cases = {
      // negative / zero where positive is needed
      {"horizon_s: -5", {"horizon_s", "> 0", "-5"}},
      {"horizon_s: 0", {"horizon_s", "> 0"}},
      {"slot_s: 0", {"slot_s", "> 0"}},
      {"slot_s: -0.5", {"slot_s"}},
      {"max_speed_mps: 0", {"max_speed_mps", "> 0"}},
      {"max_speed_mps: -50", {"max_speed_mps"}},
      {"altitude_m: 0", {"altitude_m", "> 0"}},
      {"altitude_m: -100", {"altitude_m"}},
      {"bandwidth_hz: 0", {"bandwidth_hz", "> 0"}},
      {"bandwidth_hz: -1", {"bandwidth_hz"}},
      // NaN / inf
      {"horizon_s: .nan", {"horizon_s", "finite"}},
      {"horizon_s: .inf", {"horizon_s", "finite"}},
      {"slot_s: -.inf", {"slot_s"}},
      {"altitude_m: .nan", {"altitude_m"}},
      {"max_speed_mps: .inf", {"max_speed_mps"}},
      {"alice: [0, .nan, 0]", {"alice", "finite"}},
      {"bob: [.inf, 0, 0]", {"bob", "finite"}},
      {"eves: [[1000, 100, .nan]]", {"eves[0]", "finite"}},
      {"start: [.nan, 0]", {"start", "finite"}},
      {"end: [0, .inf]", {"end", "finite"}},
      {"source_power_dbm: .nan", {"source_power_dbm"}},
      {"relay_power_dbm: .inf", {"relay_power_dbm"}},
      {"ref_snr_db: .nan", {"ref_snr_db"}},
      {"bandwidth_hz: .inf", {"bandwidth_hz"}},
      {"solver: {relative_tolerance: .nan}", {"solver.relative_tolerance"}},
      {"solver: {time_limit_s: .inf}", {"solver.time_limit_s"}},
      // ranges
      {"source_power_dbm: 61", {"source_power_dbm", "[-100, 60]"}},
      {"relay_power_dbm: -101", {"relay_power_dbm"}},
      {"ref_snr_db: -1", {"ref_snr_db"}},
      {"ref_snr_db: 201", {"ref_snr_db"}},
      // wrong type
      {"horizon_s: abc", {"horizon_s", "number", "abc"}},
      {"horizon_s: \"100\"", {"horizon_s", "string"}},
      {"horizon_s: [100]", {"horizon_s", "number"}},
      {"horizon_s: {a: 1}", {"horizon_s"}},
      {"horizon_s:", {"horizon_s", "null"}},
      {"alice: 5", {"alice", "list of 3"}},
      {"bob: [2000, 0, zero]", {"bob[2]", "number"}},
      {"eves: [1000, 100, 0]", {"eves[0]", "list of 3"}},
      {"eves: 3", {"eves"}},
      {"start: 7", {"start", "null"}},
      {"bandwidth_hz: wide", {"bandwidth_hz"}},
      {"solver: 5", {"solver", "mapping"}},
      {"solver: {max_outer_iterations: 2.5}", {"solver.max_outer_iterations", "integer"}},
      {"solver: {ipopt_max_iterations: many}", {"solver.ipopt_max_iterations", "integer"}},
      {"solver: {verbose: maybe}", {"solver.verbose", "true or false"}},
      {"- 1\n- 2", {"top level", "mapping"}},
      // bad vector length
      {"alice: [0, 0]", {"alice", "3 numbers"}},
      {"bob: [0, 0, 0, 0]", {"bob", "3 numbers"}},
      {"eves: [[1000, 100]]", {"eves[0]", "3 numbers"}},
      {"start: [200]", {"start", "2 numbers"}},
      {"end: [1, 2, 3]", {"end", "2 numbers"}},
      // eves count
      {"eves: []", {"eves", "between 1 and"}},
      {too_many_eves, {"eves", "between 1 and", std::to_string(urp::kMaxEves)}},
      // N < 2 and N above the cap
      {"slot_s: 80", {"slot_s", ">= 2"}},
      {"horizon_s: 0.6\nslot_s: 0.5", {"slot_s", ">= 2", "N = 1"}},
      {"slot_s: 0.001", {"slot_s", "cap", std::to_string(urp::kMaxSlots), "increase slot_s"}},
      {"horizon_s: 1e300\nslot_s: 1e-300", {"horizon_s", "at most"}},
      {"horizon_s: 1e6\nslot_s: 1e-300", {"slot_s", "cap"}},
      // endpoints farther apart than the UAV can fly
      {"start: [0, 0]\nend: [100000, 0]", {"start/end", "reach", "100000"}},
      {"horizon_s: 10\nslot_s: 0.5\nstart: [200, -100]\nend: [1800, -100]", {"start/end", "reach"}},
      // altitude must clear every ground node
      {"altitude_m: 50\neves: [[1000, 100, 60]]", {"altitude_m", "eves[0]"}},
      {"alice: [0, 0, 100]", {"altitude_m", "alice"}},
      {"bob: [2000, 0, 150]", {"altitude_m", "bob"}},
      // solver option rules
      {"solver: {max_outer_iterations: 0}", {"solver.max_outer_iterations", "[1, 100000]"}},
      {"solver: {max_inner_iterations: -1}", {"solver.max_inner_iterations"}},
      {"solver: {inner_iterations_per_outer: 100001}", {"solver.inner_iterations_per_outer"}},
      {"solver: {ipopt_max_iterations: 0}", {"solver.ipopt_max_iterations"}},
      {"solver: {relative_tolerance: 0}", {"solver.relative_tolerance", "> 0"}},
      {"solver: {ipopt_tolerance: -1e-8}", {"solver.ipopt_tolerance"}},
      {"solver: {ipopt_print_level: 13}", {"solver.ipopt_print_level", "[0, 12]"}},
      {"solver: {ipopt_print_level: -1}", {"solver.ipopt_print_level"}},
      {"solver: {time_limit_s: -1}", {"solver.time_limit_s", ">= 0"}},
      // unknown and duplicate keys
      {"horizon: 100", {"horizon", "unknown key", "horizon_s"}},
      {"solver: {max_iterations: 5}", {"solver.max_iterations", "unknown key", "max_outer_iterations"}},
      {"horizon_s: 100\nhorizon_s: 50", {"horizon_s", "duplicate"}},
      // malformed YAML
      {"alice: [0, 0, 0\nbob: [2000, 0, 0]", {"malformed YAML", "line"}},
      {"horizon_s: 100\n  slot_s: 0.5\n bad", {"malformed YAML", "line"}},
  };

  for (const auto& c : cases) {
    const std::string msg = load_error(c.yaml);
    ASSERT_FALSE(msg.empty()) << "accepted: " << c.yaml;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "multi-line message for " << c.yaml << ": " << msg;
    for (const auto& want : c.expect) {
      EXPECT_NE(msg.find(want), std::string::npos) << "yaml: " << c.yaml << "\nmessage: " << msg
                                                    << "\nmissing: " << want;
    }
  }
}

TEST(ScenarioIo, GoodInputsAreAccepted) {
  for (const std::string yaml : {
           "start: null\nend: null",
           "start: ~\nend: [1800, -100]",
           "bandwidth_hz: null",
           "eves: [[1000, 100, 0], [500, -50, 10]]",
           "horizon_s: 1\nslot_s: 0.5\nstart: null\nend: null",  // N = 2, the minimum
           "slot_s: 0.005",                                        // N = 20000, the cap
           "solver:",
           "solver: {time_limit_s: 0, ipopt_print_level: 12, verbose: true}",
           "source_power_dbm: -100\nrelay_power_dbm: 60",
           "ref_snr_db: 0",
       }) {
    EXPECT_EQ(load_error(yaml), "") << yaml;
  }
  // Exactly at the reach: (N + 1) moves of V = 25 m with N = 200.
  EXPECT_EQ(load_error("start: [0, 0]\nend: [5025, 0]"), "");
  EXPECT_NE(load_error("start: [0, 0]\nend: [5026, 0]"), "");
}

TEST(ScenarioIo, FailedLoadLeavesTheOutputsUntouched) {
  urp::Scenario s;
  urp::PlannerOptions o;
  EXPECT_THROW(urp::load_scenario_string(with_scene("horizon_s: 50\nslot_s: -1\n"), s, o), urp::InputError);
  EXPECT_DOUBLE_EQ(s.horizon_s, 100.0);
  EXPECT_DOUBLE_EQ(s.slot_s, 0.5);
}

TEST(ScenarioIo, FileErrorsNameTheFileAndTheLine) {
  TempDir tmp;
  const fs::path bad = tmp.path() / "bad.yaml";
  {
    std::ofstream out(bad);
    out << "alice: [0, 0, 0]\nbob: [2000, 0, 0]\neves: [[1000, 100, 0]\nhorizon_s: 100\n";
  }
  urp::Scenario s;
  urp::PlannerOptions o;
  try {
    urp::load_scenario_file(bad.string(), s, o);
    FAIL() << "no error";
  } catch (const urp::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(bad.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("malformed YAML at line"), std::string::npos) << msg;
  }

  const fs::path neg = tmp.path() / "neg.yaml";
  {
    std::ofstream out(neg);
    out << with_scene("horizon_s: -5\n");
  }
  try {
    urp::load_scenario_file(neg.string(), s, o);
    FAIL() << "no error";
  } catch (const urp::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(neg.string() + ": horizon_s: must be a finite number > 0 (got -5)"), std::string::npos)
        << msg;
  }

  const std::string missing = (tmp.path() / "nope.yaml").string();
  try {
    urp::load_scenario_file(missing, s, o);
    FAIL() << "no error";
  } catch (const urp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(urp::load_scenario_file(tmp.path().string(), s, o), urp::InputError);  // a directory
}

// ---------------------------------------------------------------------------------------------
// --set overrides
// ---------------------------------------------------------------------------------------------

TEST(ScenarioIo, OverridesApplyToTheFile) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_file(source_path("config/paper.yaml"), s, o,
                          {"solver.max_outer_iterations=5", "start=null", "eves=[[1000,100,0],[500,-50,0]]",
                           "horizon_s=50", "bandwidth_hz=null", "solver.verbose=true"});
  EXPECT_EQ(o.max_outer_iterations, 5);
  EXPECT_TRUE(o.verbose);
  EXPECT_FALSE(s.start.has_value());
  ASSERT_TRUE(s.end.has_value());
  ASSERT_EQ(s.eves.size(), 2u);
  EXPECT_EQ(s.eves[1], urp::Vec3(500, -50, 0));
  EXPECT_DOUBLE_EQ(s.horizon_s, 50.0);
  EXPECT_EQ(s.slots(), 100);
  EXPECT_FALSE(s.bandwidth_hz.has_value());
}

TEST(ScenarioIo, OverridesCreateMissingBlocksAndApplyInOrder) {
  urp::Scenario s;
  urp::PlannerOptions o;
  urp::load_scenario_string(with_scene(""), s, o, {"solver.ipopt_print_level=3", "slot_s=1", "slot_s=0.25"});
  EXPECT_EQ(o.ipopt_print_level, 3);
  EXPECT_EQ(s.slots(), 400);
  urp::load_scenario_string(with_scene("solver:\n"), s, o, {"solver.relative_tolerance=1e-3"});
  EXPECT_DOUBLE_EQ(o.relative_tolerance, 1e-3);
}

TEST(ScenarioIo, BadOverridesAreInputErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"horizon_s", "--set"},              // no '='
      {"=5", "--set"},                     // no key
      {"solver..x=1", "empty key segment"},
      {"horizon_s.x=1", "not a mapping"},
      {"alice=[0, 0", "not valid YAML"},
      {"bogus=1", "bogus"},                // unknown key, found by the loader
      {"solver.bogus=1", "solver.bogus"},
      {"horizon_s=-1", "horizon_s"},       // value rules still apply
      {"horizon_s=", "horizon_s"},         // empty value = null
      {"eves=[]", "eves"},
  };
  for (const auto& c : cases) {
    const std::string msg = load_error("horizon_s: 100\n", {c.first});
    EXPECT_NE(msg.find(c.second), std::string::npos) << c.first << " -> " << msg;
  }
}

TEST(ScenarioIo, ApplyOverrideOnANode) {
  YAML::Node root = YAML::Load("horizon_s: 100\nsolver: {max_outer_iterations: 30}\n");
  urp::apply_override(root, "solver.max_outer_iterations=5");
  urp::apply_override(root, "start=null");
  urp::apply_override(root, "new.deep.key=[1, 2]");
  EXPECT_EQ(root["solver"]["max_outer_iterations"].as<int>(), 5);
  EXPECT_TRUE(root["start"].IsNull());
  EXPECT_EQ(root["new"]["deep"]["key"].size(), 2u);
  EXPECT_EQ(root["horizon_s"].as<double>(), 100.0);

  YAML::Node empty;
  urp::apply_override(empty, "horizon_s=7");
  EXPECT_EQ(empty["horizon_s"].as<double>(), 7.0);
}

// ---------------------------------------------------------------------------------------------
// Output files
// ---------------------------------------------------------------------------------------------

namespace {

urp::SolveResult fake_result(const urp::Scenario& s) {
  urp::SolveResult r;
  const int n = s.slots();
  r.plan = urp::hover_plan(n, urp::Vec2(1000.0, -50.0));
  for (int i = 0; i < n; ++i) {
    r.plan.source_power_w[i] = i + 1 < n ? 0.01 : 0.0;
    r.plan.relay_power_w[i] = i > 0 ? 0.01 : 0.0;
  }
  urp::Evaluation& e = r.evaluation;
  e.rate_relay.assign(n, 1.5);
  e.rate_bob.assign(n, 1.25);
  e.rate_eve.assign(n, 0.25);
  e.rate_eve_each.assign(1, e.rate_eve);
  e.secrecy_rate_bits_per_hz = 2.0;
  e.avg_secrecy_rate_bps_hz = 2.0 / n;
  e.secrecy_bits = std::nan("");  // written as null
  e.max_violation = 0.0;
  e.feasible = true;
  r.status = urp::SolveStatus::kConverged;
  r.message = "a \"quoted\"\nmessage";
  urp::IterateRecord first;
  first.stage = "initial";
  first.avg_secrecy_rate_bps_hz = 0.5;
  first.feasible = false;
  urp::IterateRecord second = first;
  second.outer = 1;
  second.inner = 1;
  second.stage = "trajectory";
  second.feasible = true;
  second.ipopt_iterations = 12;
  r.history = {first, second};
  r.iterations = 1;
  r.ipopt_iterations = 12;
  r.solve_time_s = 0.125;
  return r;
}

}  // namespace

TEST(OutputIo, WritesTheFourFilesWithTheirHeaders) {
  TempDir tmp;
  urp::Scenario s;
  s.horizon_s = 2.0;  // N = 4
  s.start.reset();
  s.end.reset();
  s.bandwidth_hz = 1e6;
  const urp::SolveResult r = fake_result(s);
  const fs::path dir = tmp.path() / "new" / "out";  // created
  urp::write_outputs(dir.string(), s, r, "ao");

  EXPECT_EQ(dir_entries(dir), (std::vector<std::string>{"history.csv", "plan.csv", "reference.csv", "summary.json"}));
  EXPECT_EQ(first_line(dir / "reference.csv"),
            "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,yaw_rad,yaw_rate_rad_s");
  EXPECT_EQ(first_line(dir / "plan.csv"),
            "n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve,propulsion_power_w");
  EXPECT_EQ(first_line(dir / "history.csv"),
            "outer,inner,stage,secrecy_rate_bits_per_hz,avg_secrecy_rate_bps_hz,max_violation,feasible,"
            "ipopt_iterations,elapsed_s");

  const std::string plan = read_text(dir / "plan.csv");
  EXPECT_EQ(std::count(plan.begin(), plan.end(), '\n'), 1 + 4);
  // A free start's first slot has no move into it: an empty propulsion_power_w cell.
  EXPECT_NE(plan.find("\n1,0.25,1000,-50,100,0.01,0,1.5,1.25,0.25,\n"), std::string::npos) << plan;
  EXPECT_NE(plan.find("\n4,1.75,1000,-50,100,0,0.01,"), std::string::npos) << plan;

  const std::string hist = read_text(dir / "history.csv");
  EXPECT_EQ(std::count(hist.begin(), hist.end(), '\n'), 1 + 2);
  EXPECT_NE(hist.find("\n1,1,trajectory,"), std::string::npos) << hist;

  const std::string json = read_text(dir / "summary.json");
  for (const std::string key :
       {"\"avg_secrecy_rate_bps_hz\": 0.5,", "\"secrecy_rate_bits_per_hz\": 2,", "\"secrecy_bits\": null",
        "\"feasible\": true", "\"max_violation\": 0,", "\"worst_constraint\"", "\"violations\": {\"mobility\": 0",
        "\"causality_eve\": 0,", "\"no_fly\": 0, \"flight_area\": 0, \"accel\": 0, \"energy\": 0, \"min_speed\": 0}", "\"no_fly_violation_m\": 0,", "\"iterations\": 1,", "\"ipopt_iterations\": 12,", "\"solve_time_s\": 0.125,",
        "\"status\": ", "\"message\": \"a \\\"quoted\\\"\\nmessage\"", "\"mode\": \"ao\"", "\"N\": 4,",
        "\"slot_s\": 0.5,", "\"initial_avg_secrecy_rate_bps_hz\": 0.5,", "\"initial_feasible\": false",
        "\"bandwidth_hz\": 1000000,", "\"free_start\": true"}) {
    EXPECT_NE(json.find(key), std::string::npos) << "missing " << key << " in\n" << json;
  }
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;

  // Writing again replaces the files and leaves no temporaries.
  urp::write_outputs(dir.string(), s, r, "power");
  EXPECT_EQ(dir_entries(dir), (std::vector<std::string>{"history.csv", "plan.csv", "reference.csv", "summary.json"}));
  EXPECT_NE(read_text(dir / "summary.json").find("\"mode\": \"power\""), std::string::npos);
}

TEST(OutputIo, FullPrecisionNumbers) {
  TempDir tmp;
  urp::Scenario s;
  s.horizon_s = 1.0;
  urp::SolveResult r = fake_result(s);
  r.plan.x_m[0] = 0.1 + 0.2;  // 0.30000000000000004
  urp::write_outputs(tmp.path().string(), s, r, "ao");
  EXPECT_NE(read_text(tmp.path() / "plan.csv").find("0.30000000000000004"), std::string::npos);
}

TEST(OutputIo, AFailedWriteLeavesNoFiles) {
  TempDir tmp;
  urp::Scenario s;
  s.horizon_s = 1.0;
  const urp::SolveResult r = fake_result(s);

  // The target "directory" is a file.
  const fs::path file = tmp.path() / "not_a_dir";
  { std::ofstream(file) << "x"; }
  EXPECT_THROW(urp::write_outputs(file.string(), s, r, "ao"), urp::OutputError);
  EXPECT_THROW(urp::write_outputs((file / "sub").string(), s, r, "ao"), urp::OutputError);
  EXPECT_EQ(dir_entries(tmp.path()), std::vector<std::string>{"not_a_dir"});
  EXPECT_EQ(read_text(file), "x");

  // One of the final names is taken by a directory: nothing at all is written.
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out / "summary.json");
  EXPECT_THROW(urp::write_outputs(out.string(), s, r, "ao"), urp::OutputError);
  EXPECT_EQ(dir_entries(out), std::vector<std::string>{"summary.json"});
}

// ---------------------------------------------------------------------------------------------
// Issue 14 item 10: small things the adversarial run found in the loader
// ---------------------------------------------------------------------------------------------

// A tagged scalar is not a number, whatever its text: `!!str 100` is a string.
TEST(ScenarioIo, TaggedScalarsAreNotNumbers) {
  for (const std::string yaml : {"horizon_s: !!str 100", "horizon_s: !!float 100", "slot_s: !custom 0.5",
                                 "solver: {max_outer_iterations: !!int 5}", "alice: [0, !!str 0, 0]"}) {
    const std::string msg = load_error(yaml);
    EXPECT_NE(msg.find("must be"), std::string::npos) << "accepted or odd message for " << yaml << ": " << msg;
    EXPECT_NE(msg.find("tagged"), std::string::npos) << yaml << " -> " << msg;
  }
  EXPECT_EQ(load_error("horizon_s: 100"), "");  // the untagged scalar still reads
  EXPECT_EQ(load_error("horizon_s: &h 100\nslot_s: 0.5\nsolver: {time_limit_s: *h}"), "") << "an alias is plain";
}

TEST(ScenarioIo, MultiDocumentFilesAreRefused) {
  const std::string msg = load_error("slot_s: 0.5\n---\nslot_s: 4\n");
  EXPECT_NE(msg.find("top level: holds more than one YAML document"), std::string::npos) << msg;
  urp::Scenario s;
  urp::PlannerOptions o;
  EXPECT_NO_THROW(urp::load_scenario_string("---\n" + with_scene("slot_s: 0.5\n") + "...\n", s, o))
      << "one document with explicit markers is fine";
}

// fuzz_scenario_yaml found that yaml-cpp's LoadAll never returns on a stray top-level ',': the
// loader must answer with an error naming the byte, and quickly.
TEST(ScenarioIo, AStrayFlowIndicatorIsMalformedNotAHang) {
  for (const std::string yaml : {",", ", 0]\neves: [[1000, 100, 0]]\nhorizon_s: 2001\nslot_s: 0.1\n",
                                 "slot_s: 0.5\n,\n"}) {
    const auto start = std::chrono::steady_clock::now();
    const std::string msg = load_error(yaml);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << "for " << yaml << ": " << msg;
    EXPECT_LT(elapsed_s, 5.0) << "the loader took " << elapsed_s << " s on " << yaml;
  }
}

// --set errors are about the command line, not the file: no "paper.yaml:" prefix.
TEST(ScenarioIo, OverrideErrorsAreNotPrefixedWithTheFile) {
  const std::string paper = source_path("config/paper.yaml");
  auto error = [&](const std::vector<std::string>& overrides) {
    urp::Scenario s;
    urp::PlannerOptions o;
    try {
      urp::load_scenario_file(paper, s, o, overrides);
    } catch (const urp::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (const auto& [ov, expected] : std::vector<std::pair<std::string, std::string>>{
           {"horizon_s", "--set: expected key=value"},
           {"alice=[0, 0", "--set alice: value"},
           {"alice=[1e200,0,0]", "--set alice: every coordinate"},
           {"solver.time_limit_s=-1", "--set solver.time_limit_s: must be"},
           {"eves=[]", "--set eves: must list between 1 and"},
       }) {
    const std::string msg = error({ov});
    EXPECT_EQ(msg.rfind(expected, 0), 0u) << ov << " -> " << msg;
    EXPECT_EQ(msg.find(paper), std::string::npos) << ov << " -> " << msg;
  }
  // An error in the file itself still names the file, even with overrides given.
  TempDir tmp;
  const fs::path bad = tmp.path() / "bad.yaml";
  { std::ofstream(bad) << with_scene("horizon_s: -5\n"); }
  urp::Scenario s;
  urp::PlannerOptions o;
  try {
    urp::load_scenario_file(bad.string(), s, o, {"slot_s=0.5"});
    ADD_FAILURE() << "accepted horizon_s -5";
  } catch (const urp::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ": horizon_s", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Issue 14 item 4: the output set is replaced as a set
// ---------------------------------------------------------------------------------------------

namespace {

// Reads `name` through a directory descriptor (openat), as a reader that opened DIR once does.
std::string read_at(int dir_fd, const char* name) {
  const int fd = ::openat(dir_fd, name, O_RDONLY);
  if (fd < 0) return "<missing>";
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
  ::close(fd);
  return text;
}

}  // namespace

// A reader holding the directory open sees the old set, or (once the old set is deleted) no file,
// but never a file of the new run: the new set arrives as a different directory. With
// file-by-file renames into DIR it read the new plan.csv beside the old summary.json.
TEST(OutputIo, AReaderNeverSeesAMixOfTwoRuns) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "out";
  urp::Scenario small, large;
  small.horizon_s = 2.0;  // N = 4
  large.horizon_s = 4.0;  // N = 8
  urp::write_outputs(dir.string(), small, fake_result(small), "ao");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  const std::string old_plan = read_at(fd, "plan.csv"), old_summary = read_at(fd, "summary.json");

  urp::write_outputs(dir.string(), large, fake_result(large), "ao");
  for (const auto& [name, old_text] : {std::pair<const char*, std::string>{"plan.csv", old_plan}, {"summary.json", old_summary}}) {
    const std::string seen = read_at(fd, name);
    EXPECT_TRUE(seen == old_text || seen == "<missing>") << "the open directory now holds the new " << name << ":\n" << seen;
  }
  ::close(fd);
  EXPECT_NE(read_text(dir / "summary.json").find("\"N\": 8,"), std::string::npos) << "DIR now holds the new set";
  const std::string plan = read_text(dir / "plan.csv");
  EXPECT_EQ(std::count(plan.begin(), plan.end(), '\n'), 1 + 8);
  EXPECT_EQ(dir_entries(tmp.path()), std::vector<std::string>{"out"}) << "no staging directory left behind";
}

TEST(OutputIo, FilesOfAnEarlierRunThatThisRunDoesNotWriteAreRemoved) {
  TempDir tmp;
  urp::Scenario s;
  s.horizon_s = 2.0;
  urp::SolveResult with_iterates = fake_result(s);
  with_iterates.iterate_plans.assign(with_iterates.history.size(), with_iterates.plan);
  urp::write_outputs(tmp.path().string(), s, with_iterates, "ao");
  EXPECT_TRUE(fs::exists(tmp.path() / "iterates.csv"));
  urp::write_outputs(tmp.path().string(), s, fake_result(s), "ao");
  EXPECT_EQ(dir_entries(tmp.path()), (std::vector<std::string>{"history.csv", "plan.csv", "reference.csv", "summary.json"}))
      << "a stale iterates.csv would sit beside a newer plan";
}

// The directory is replaced whole, so one holding anything else is refused, untouched.
TEST(OutputIo, ADirectoryWithOtherFilesIsNotReplaced) {
  TempDir tmp;
  urp::Scenario s;
  s.horizon_s = 2.0;
  { std::ofstream(tmp.path() / "notes.txt") << "mine"; }
  { std::ofstream(tmp.path() / "plan.csv") << "old"; }
  try {
    urp::write_outputs(tmp.path().string(), s, fake_result(s), "ao");
    ADD_FAILURE() << "replaced a directory holding notes.txt";
  } catch (const urp::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(urp::check_output_directory(tmp.path().string()), urp::OutputError);
  EXPECT_EQ(dir_entries(tmp.path()), (std::vector<std::string>{"notes.txt", "plan.csv"}));
  EXPECT_EQ(read_text(tmp.path() / "plan.csv"), "old");
}
