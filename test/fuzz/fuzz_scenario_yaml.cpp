// libFuzzer target: the YAML scenario loader and validator (scenario_io.h), as relay_plan uses it.
//
// Input: the YAML document, optionally followed by NUL-separated `--set` overrides
// ("<yaml>\0key=value\0key=value..."), so the override parser is fuzzed as well.
//
// Contract checked: every input is either accepted (and the result then passes validate() again)
// or rejected with an InputError with a non-empty message, leaving the caller's scenario and
// options untouched. Any other exception, a crash, a sanitizer report, a leak or a hang is a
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

namespace urp = uav_relay_planner;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario_yaml: FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

template <typename V>
bool same_vec(const V& a, const V& b) {
  for (int i = 0; i < a.size(); ++i) {
    if (!same(a[i], b[i])) return false;
  }
  return true;
}

template <typename V>
bool same_opt(const std::optional<V>& a, const std::optional<V>& b) {
  return a.has_value() == b.has_value() && (!a || same_vec(*a, *b));
}

// The fields known today; a field added later is simply not compared here.
bool same_scenario(const urp::Scenario& a, const urp::Scenario& b) {
  if (a.eves.size() != b.eves.size()) return false;
  for (std::size_t k = 0; k < a.eves.size(); ++k) {
    if (!same_vec(a.eves[k], b.eves[k])) return false;
  }
  return same_vec(a.alice, b.alice) && same_vec(a.bob, b.bob) && same(a.altitude_m, b.altitude_m) &&
         same(a.horizon_s, b.horizon_s) && same(a.slot_s, b.slot_s) && same(a.max_speed_mps, b.max_speed_mps) &&
         same_opt(a.start, b.start) && same_opt(a.end, b.end) && same(a.source_power_dbm, b.source_power_dbm) &&
         same(a.relay_power_dbm, b.relay_power_dbm) && same(a.ref_snr_db, b.ref_snr_db) &&
         a.bandwidth_hz.has_value() == b.bandwidth_hz.has_value() &&
         (!a.bandwidth_hz || same(*a.bandwidth_hz, *b.bandwidth_hz));
}

bool same_options(const urp::PlannerOptions& a, const urp::PlannerOptions& b) {
  return a.max_outer_iterations == b.max_outer_iterations && a.max_inner_iterations == b.max_inner_iterations &&
         a.inner_iterations_per_outer == b.inner_iterations_per_outer &&
         same(a.relative_tolerance, b.relative_tolerance) && a.ipopt_max_iterations == b.ipopt_max_iterations &&
         same(a.ipopt_tolerance, b.ipopt_tolerance) && a.ipopt_print_level == b.ipopt_print_level &&
         a.warm_start == b.warm_start && a.starts == b.starts && same(a.time_limit_s, b.time_limit_s) &&
         a.verbose == b.verbose;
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
    if (!same_scenario(scenario, default_scenario) || !same_options(options, default_options)) {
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
  return 0;
}
