// The settings table (io/scenario_schema.h): it is the loader, it writes what it reads, its ranges
// are the validators', and the README's key table is made from it.
#include <gtest/gtest.h>

#include "../support/source_files.h"

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/scenario_schema.h"
#include "uav_relay_planner/io/yaml_values.h"

namespace urp = uav_relay_planner;
using urp::KeyKind;
using urp::SchemaKey;
using urp::Settings;

using uav_relay_planner_test::read_source;

namespace {

bool is_group(const SchemaKey& k) { return k.kind == KeyKind::kGroup || k.kind == KeyKind::kOptionalGroup; }

// Whether every optional group above `k` is there in `s` (so the key has a value to compare).
bool reachable(const SchemaKey& k, const Settings& s) {
  for (std::string p = k.parent(); !p.empty(); p = p.find('.') == std::string::npos ? "" : p.substr(0, p.rfind('.'))) {
    const SchemaKey* g = urp::find_schema_key(p);
    if (g && g->kind == KeyKind::kOptionalGroup && !g->present(s)) return false;
  }
  return true;
}

// A value for the key through its own reader: what a user could write.
void set_key(const SchemaKey& k, const std::string& yaml_value, Settings& s) { k.read(YAML::Load(yaml_value), s); }

// Random values for each key. Numbers within the key's range (log-uniform across wide ranges, so
// both ends are reached); the rest by hand. Cross-key rules are left to the validators: a sample
// they refuse is drawn again.
class SettingsSampler {
 public:
  explicit SettingsSampler(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool coin(double p = 0.5) { return uniform(0.0, 1.0) < p; }

  double number_in(const urp::NumberRange& r) {
    const double hi = std::isinf(r.hi) ? std::max(1e6, r.lo + 1e6) : r.hi;
    for (;;) {
      double v;
      if (r.lo >= 0.0 && hi > 1e3 * std::max(r.lo, 1e-3)) {
        const double a = std::max(r.lo, hi * 1e-7);
        v = a * std::pow(hi / a, uniform(0.0, 1.0));
        if (coin(0.05)) v = r.lo;  // the bound itself, where it is allowed
      } else {
        v = uniform(r.lo, hi);
      }
      if (r.contains(v)) return v;
    }
  }

  std::string point(int dims, double span, double z_lo = -50.0, double z_hi = 50.0) {
    std::string out = "[" + urp::yaml_values::number(uniform(-span, span)) + ", " + urp::yaml_values::number(uniform(-span, span));
    if (dims == 3) out += ", " + urp::yaml_values::number(uniform(z_lo, z_hi));
    return out + "]";
  }

  std::string zones() {
    std::string out = "[";
    const int n = std::uniform_int_distribution<int>(0, 3)(rng_);
    for (int i = 0; i < n; ++i) {
      out += i ? ", " : "";
      if (coin()) {
        out += "{center: " + point(2, 3000.0) + ", radius_m: " + urp::yaml_values::number(uniform(1.0, 300.0)) + "}";
      } else {  // a convex polygon: points on a circle, in order
        const int m = std::uniform_int_distribution<int>(3, 7)(rng_);
        const double cx = uniform(-3000, 3000), cy = uniform(-3000, 3000), r = uniform(5.0, 300.0), phase = uniform(0, 1);
        out += "{vertices: [";
        for (int k = 0; k < m; ++k) {
          const double a = 2.0 * M_PI * (k + phase) / m;
          out += (k ? ", " : "") + std::string("[") + urp::yaml_values::number(cx + r * std::cos(a)) + ", " +
                 urp::yaml_values::number(cy + r * std::sin(a)) + "]";
        }
        out += "]}";
      }
    }
    return out + "]";
  }

  std::string eves() {
    const int n = std::uniform_int_distribution<int>(1, 4)(rng_);
    const bool radii = coin();
    std::string out = "[";
    for (int k = 0; k < n; ++k) {
      out += k ? ", " : "";
      out += radii ? "{position: " + point(3, 3000.0) + ", uncertainty_radius_m: " + urp::yaml_values::number(uniform(0, 200)) + "}"
                   : point(3, 3000.0);
    }
    return out + "]";
  }

  std::string area() {
    if (coin(0.3)) return "null";
    const double x = uniform(-5000, 0), y = uniform(-5000, 0);
    return "{min_x: " + urp::yaml_values::number(x) + ", max_x: " + urp::yaml_values::number(x + uniform(1, 1e4)) +
           ", min_y: " + urp::yaml_values::number(y) + ", max_y: " + urp::yaml_values::number(y + uniform(1, 1e4)) + "}";
  }

  // A mission under way that the scene allows: a fixed start, one information value per eve,
  // buffers within what was received, energy within the budgets.
  void initial_state(Settings& s) {
    if (coin(0.3)) {
      s.scenario.initial_state.reset();
      return;
    }
    urp::Scenario& sc = s.scenario;
    if (!sc.start) sc.start = urp::Vec2(uniform(-500, 500), uniform(-500, 500));
    urp::InitialState st;
    st.elapsed_s = coin(0.1) ? 0.0 : uniform(0.0, 200.0);
    const double v = uniform(0.0, sc.max_speed_mps), a = uniform(0, 2 * M_PI);
    st.velocity_mps = urp::Vec2(v * std::cos(a), v * std::sin(a));
    if (coin()) st.flown_velocity_mps = urp::Vec2(v * std::sin(a), -v * std::cos(a));
    st.relay_received_bits_per_hz = uniform(0.0, 500.0);
    st.relay_buffer_bits_per_hz = st.relay_received_bits_per_hz * uniform(0, 1);
    for (size_t k = 0; k < sc.eves.size(); ++k) st.eve_information_bits_per_hz.push_back(st.relay_received_bits_per_hz * uniform(0, 1));
    const double span_s = st.elapsed_s + sc.horizon_s;
    st.source_energy_j = urp::dbm_to_w(sc.source_power_dbm) * span_s * uniform(0, 0.9);
    st.relay_energy_j = urp::dbm_to_w(sc.relay_power_dbm) * span_s * uniform(0, 0.9);
    st.propulsion_energy_j = uniform(0.0, 1e5);
    sc.initial_state = st;
  }

  // One key drawn anew.
  void draw(const SchemaKey& k, Settings& s) {
    const std::string& p = k.path;
    if (p == "alice" || p == "bob") return set_key(k, point(3, 3000.0), s);
    if (p == "eves") return set_key(k, eves(), s);
    if (p == "start" || p == "end") return set_key(k, coin(0.3) ? "null" : point(2, 1500.0), s);
    if (p == "no_fly_zones") return set_key(k, zones(), s);
    if (p == "flight_area") return set_key(k, area(), s);
    if (p == "vehicle.start_velocity_mps") return set_key(k, point(2, 30.0), s);
    if (p == "initial_state.velocity_mps") return set_key(k, point(2, 5.0), s);
    if (p == "initial_state.flown_velocity_mps") return set_key(k, coin(0.3) ? "null" : point(2, 5.0), s);
    if (p == "initial_state.eve_information_bits_per_hz") {
      std::string list = "[";
      for (size_t e = 0; e < s.scenario.eves.size(); ++e)
        list += (e ? ", " : "") + urp::yaml_values::number(uniform(0.0, s.scenario.initial_state->relay_received_bits_per_hz));
      return set_key(k, list + "]", s);
    }
    switch (k.kind) {
      case KeyKind::kNumber: return set_key(k, urp::yaml_values::number(number_in(*k.range)), s);
      case KeyKind::kOptionalNumber:
        return set_key(k, coin(0.3) ? "null" : urp::yaml_values::number(number_in(*k.range)), s);
      case KeyKind::kInteger: {
        const long long lo = static_cast<long long>(k.range->lo), hi = static_cast<long long>(k.range->hi);
        return set_key(k, std::to_string(std::uniform_int_distribution<long long>(lo, hi)(rng_)), s);
      }
      case KeyKind::kBool: return set_key(k, coin() ? "true" : "false", s);
      case KeyKind::kName: return set_key(k, k.names[std::uniform_int_distribution<size_t>(0, k.names.size() - 1)(rng_)], s);
      default: break;
    }
    ADD_FAILURE() << "the sampler has no value for " << p << ": give it one";
  }

  // The paper's defaults with each key drawn anew with probability p.
  Settings sample(double p) {
    Settings s;
    for (const SchemaKey& k : urp::scenario_schema()) {
      if (is_group(k) || !k.read || !reachable(k, s) || !coin(p)) continue;
      draw(k, s);
    }
    if (coin(0.5)) initial_state(s);
    return s;
  }

 private:
  std::mt19937 rng_;
};

bool valid(const Settings& s) {
  try {
    urp::validate_scene(s.scenario);
    urp::validate(s.options);
    return true;
  } catch (const urp::InputError&) {
    return false;
  }
}

Settings load_back(const std::string& yaml) {
  Settings b;
  urp::load_scenario_string(yaml, b.scenario, b.options);
  return b;
}

// Keys whose value in `s` is not the default one (an absent optional group's keys: none).
void mark_changed(const Settings& s, std::set<std::string>& changed) {
  const Settings defaults;
  for (const SchemaKey& k : urp::scenario_schema()) {
    if (!k.equal || !reachable(k, s)) continue;
    if (!reachable(k, defaults) || !k.equal(s, defaults)) changed.insert(k.path);
  }
}

}  // namespace

TEST(ScenarioSchema, EveryKeyHasAReaderAWriterAComparisonAndADocLine) {
  std::set<std::string> paths;
  for (const SchemaKey& k : urp::scenario_schema()) {
    EXPECT_TRUE(paths.insert(k.path).second) << k.path << " is declared twice";
    EXPECT_FALSE(k.doc.empty()) << k.path << " has no doc line";
    EXPECT_FALSE(k.type.empty()) << k.path << " has no type";
    if (!k.parent().empty()) EXPECT_TRUE(paths.count(k.parent())) << k.path << ": its group " << k.parent() << " must come first";
    if (is_group(k)) continue;
    EXPECT_TRUE(k.read && k.write && k.equal) << k.path;
    const bool numeric = k.kind == KeyKind::kNumber || k.kind == KeyKind::kOptionalNumber || k.kind == KeyKind::kInteger;
    EXPECT_EQ(numeric, k.range.has_value()) << k.path << ": a number states its range, and only a number";
  }
}

// Claim: to_yaml() is lossless. For random valid settings (every key drawn), load(to_yaml(s)) == s
// key by key, and writing the loaded settings gives the same text.
TEST(ScenarioSchema, LoadOfToYamlIsTheSameSettingsForRandomValidScenarios) {
  std::set<std::string> changed;
  int accepted = 0, refused = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    SettingsSampler sampler(seed);
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Settings s = sampler.sample(0.15);
      if (!valid(s)) {
        ++refused;
        continue;
      }
      ++accepted;
      const std::string yaml = urp::to_yaml(s);
      Settings back;
      try {
        back = load_back(yaml);
      } catch (const urp::InputError& e) {
        FAIL() << "seed " << seed << " attempt " << attempt << ": to_yaml wrote what the loader refuses: " << e.what() << "\n"
               << yaml;
      }
      std::string diff;
      ASSERT_TRUE(urp::same_settings(s, back, &diff)) << "seed " << seed << " attempt " << attempt << ": " << diff << "\n" << yaml;
      ASSERT_EQ(urp::to_yaml(back), yaml) << "seed " << seed << " attempt " << attempt;
      mark_changed(s, changed);
    }
  }
  EXPECT_GT(accepted, 1000) << "the sampler should mostly draw valid settings (" << refused << " refused)";
  for (const SchemaKey& k : urp::scenario_schema()) {
    if (is_group(k)) continue;
    EXPECT_TRUE(changed.count(k.path)) << k.path << " never took a non-default value in " << accepted
                                       << " valid samples: the round trip did not cover it";
  }
}

// Claim: the comparison the round trip rests on sees every key: change one key and the settings
// differ, naming that key.
TEST(ScenarioSchema, SameSettingsNamesAnyOneChangedKey) {
  SettingsSampler sampler(7);
  Settings base;
  sampler.initial_state(base);
  while (!base.scenario.initial_state) sampler.initial_state(base);
  ASSERT_TRUE(valid(base));
  for (const SchemaKey& k : urp::scenario_schema()) {
    if (is_group(k)) continue;
    Settings other = base;
    for (int tries = 0; tries < 50 && k.equal(other, base); ++tries) sampler.draw(k, other);
    ASSERT_FALSE(k.equal(other, base)) << k.path << ": the sampler could not change it";
    std::string diff;
    EXPECT_FALSE(urp::same_settings(base, other, &diff)) << k.path;
    EXPECT_EQ(diff.rfind(k.path + ":", 0), 0u) << k.path << " changed, but the first difference named is: " << diff;
  }
}

// Claim: each number's range in the table is the one the loader and validators enforce. At a finite
// bound, the first value outside is refused naming the key, and the bound (or the first value
// inside an open bound) is not refused on this key's account.
TEST(ScenarioSchema, EveryNumericRangeIsTheOneTheValidatorsEnforce) {
  Settings base;
  base.scenario.max_energy_j = 1e9;  // energy_reserve_j needs a budget to be checked on its own
  SettingsSampler sampler(11);
  while (!base.scenario.initial_state) sampler.initial_state(base);
  base.scenario.initial_state->relay_buffer_bits_per_hz = 0.0;  // so received may go to its bound 0
  for (double& e : base.scenario.initial_state->eve_information_bits_per_hz) e = 0.0;
  ASSERT_TRUE(valid(base));
  const std::string base_yaml = urp::to_yaml(base);
  // Rules on the same key beyond its range (stated in its rule): slot_s near 0 gives too many
  // slots, a tiny altitude_m is below the ground nodes, 1e4 Hz over the horizon too many samples.
  const std::set<std::string> cross_rules = {"slot_s", "altitude_m", "vehicle.setpoint_rate_hz"};

  auto error_about = [&](const SchemaKey& k, const std::string& value) -> std::string {
    Settings s;
    try {
      urp::load_scenario_string(base_yaml, s.scenario, s.options, {k.path + "=" + value});
    } catch (const urp::InputError& e) {
      return e.about(k.path) ? std::string(e.what()) : std::string();
    }
    return std::string();
  };
  int probes = 0;
  for (const SchemaKey& k : urp::scenario_schema()) {
    if (!k.range) continue;
    const urp::NumberRange& r = *k.range;
    const bool integer = k.kind == KeyKind::kInteger;
    auto text = [&](double v) { return integer ? std::to_string(static_cast<long long>(v)) : urp::yaml_values::number(v); };
    auto step = [&](double v, double dir) { return integer ? v + dir : std::nextafter(v, dir * INFINITY); };
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? r.lo : r.hi;
      if (std::isinf(bound)) continue;
      const bool open = side == 0 ? r.lo_open : r.hi_open;
      const double outward = side == 0 ? -1.0 : 1.0;
      const double outside = open ? bound : step(bound, outward);
      const double inside = open ? step(bound, -outward) : bound;
      EXPECT_FALSE(error_about(k, text(outside)).empty())
          << k.path << " = " << text(outside) << " lies outside " << r.text() << " but is not refused naming " << k.path;
      if (!cross_rules.count(k.path))
        EXPECT_EQ(error_about(k, text(inside)), "") << k.path << " = " << text(inside) << " lies inside " << r.text();
      ++probes;
    }
  }
  EXPECT_GT(probes, 60);
}

TEST(ScenarioSchema, ReadmeKeyTableIsTheSchemas) {
  const std::string readme = read_source("README.md");
  const std::string begin = "<!-- key table: begin -->\n", end = "<!-- key table: end -->";
  const auto b = readme.find(begin), e = readme.find(end);
  ASSERT_NE(b, std::string::npos) << "README.md has no key table markers";
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(readme.substr(b + begin.size(), e - b - begin.size()), urp::schema_markdown())
      << "README.md's key table is stale: replace it by the output of relay_plan --list-keys";
}

// Claim: the config files load, and what they load writes and reads back unchanged.
TEST(ScenarioSchema, ShippedConfigsRoundTrip) {
  for (const char* name : {"paper.yaml", "paper_free.yaml", "paper_obstacles.yaml", "quadrotor.yaml"}) {
    Settings s;
    urp::load_scenario_file(std::string(UAV_RELAY_PLANNER_SOURCE_DIR) + "/config/" + name, s.scenario, s.options);
    std::string diff;
    EXPECT_TRUE(urp::same_settings(s, load_back(urp::to_yaml(s)), &diff)) << name << ": " << diff;
  }
}

// The fuzzer's dictionary (test/fuzz/scenario_yaml.dict) names every key, so fuzz_scenario_yaml
// reaches each one; a key added to the table and not there fails here.
TEST(ScenarioSchema, FuzzDictionaryNamesEveryKey) {
  const std::string dict = read_source("test/fuzz/scenario_yaml.dict");
  ASSERT_FALSE(dict.empty());
  for (const SchemaKey& k : urp::scenario_schema())
    EXPECT_NE(dict.find("\"" + k.name() + "\""), std::string::npos)
        << "test/fuzz/scenario_yaml.dict lacks \"" << k.name() << "\" (" << k.path << ")";
}
