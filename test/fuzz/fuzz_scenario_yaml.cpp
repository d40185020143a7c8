// libFuzzer target: the YAML scenario loader and validator (scenario_io.h), as relay_plan uses it.
//
// Input: the YAML document, optionally followed by NUL-separated `--set` overrides
// ("<yaml>\0key=value\0key=value..."), so the override parser is fuzzed as well.
//
// Contract checked: every input is either accepted (and the result then passes validate() again,
// and writes with to_yaml() to a document that loads back to the same settings, key by key) or
// rejected with an InputError with a non-empty message, leaving the caller's scenario and options
// untouched. Any other exception, a crash, a sanitizer report, a leak or a hang is a
// finding (the process aborts).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/scenario_schema.h"

namespace urp = uav_relay_planner;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario_yaml: FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Every key, compared by the settings table (so a key added later is compared too).
bool same(const urp::Scenario& a, const urp::PlannerOptions& ao, const urp::Scenario& b, const urp::PlannerOptions& bo,
          std::string* diff = nullptr) {
  return urp::same_settings({a, ao}, {b, bo}, diff);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string::npos) {
    std::size_t pos = nul + 1;
    while (pos <= input.size()) {
      const std::size_t next = input.find('\0', pos);
      overrides.push_back(input.substr(pos, next == std::string::npos ? std::string::npos : next - pos));
      if (next == std::string::npos) break;
      pos = next + 1;
    }
  }

  const urp::Scenario default_scenario;
  const urp::PlannerOptions default_options;
  urp::Scenario scenario = default_scenario;
  urp::PlannerOptions options = default_options;
  try {
    urp::load_scenario_string(yaml, scenario, options, overrides);
  } catch (const urp::InputError& e) {
    if (std::string(e.what()).empty()) finding("InputError with an empty message", "");
    if (!same(scenario, options, default_scenario, default_options)) {
      finding("a rejected load changed the caller's scenario or options", e.what());
    }
    return 0;
  } catch (const std::exception& e) {
    finding("exception other than InputError", e.what());
  } catch (...) {
    finding("non-std exception", "");
  }

  // Accepted: the result must be valid.
  try {
    urp::validate_scene(scenario);  // the loader's promise; endpoints are checked per mode
    urp::validate(options);
  } catch (const std::exception& e) {
    finding("an accepted scenario fails validate()", e.what());
  }
  // Accepted: it writes and reads back whole (the plan message and scenario.yaml rely on it).
  const std::string written = urp::to_yaml(scenario, options);
  urp::Scenario back_scenario;
  urp::PlannerOptions back_options;
  try {
    urp::load_scenario_string(written, back_scenario, back_options);
  } catch (const std::exception& e) {
    finding("to_yaml() of an accepted scenario does not load", std::string(e.what()) + "\n" + written);
  }
  std::string diff;
  if (!same(scenario, options, back_scenario, back_options, &diff))
    finding("to_yaml() of an accepted scenario loads back different", diff + "\n" + written);
  return 0;
}
