// plan.csv, history.csv and summary.json writers (output_io.h).
#include "uav_relay_planner/io/output_io.h"

#include "uav_relay_planner/flight/reference.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/xattr.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

#include <cmath>
#include <cstdio>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "uav_relay_planner/model/format.h"

namespace uav_relay_planner {

std::string json_number(double v) { return std::isfinite(v) ? format_number(v, 17) : "null"; }

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

namespace {

namespace fs = std::filesystem;

// Full precision; non-finite values as nan/inf/-inf (CSV) or null (JSON).
std::string csv_num(double v) { return format_number(v, 17); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double at(const std::vector<double>& v, std::size_t i) {
  return i < v.size() ? v[i] : std::nan("");
}

}  // namespace

std::string format_plan_csv(const Scenario& scenario, const SolveResult& result) {
  const Plan& p = result.plan;
  const Evaluation& e = result.evaluation;
  std::ostringstream out;
  out << "n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve,propulsion_power_w\n";
  for (std::size_t i = 0; i < p.x_m.size(); ++i) {
    const double t = (static_cast<double>(i) + 0.5) * scenario.slot_s;  // slot midpoint
    out << (i + 1) << ',' << csv_num(t) << ',' << csv_num(p.x_m[i]) << ',' << csv_num(at(p.y_m, i)) << ','
        << csv_num(scenario.altitude_m) << ',' << csv_num(at(p.source_power_w, i)) << ','
        << csv_num(at(p.relay_power_w, i)) << ',' << csv_num(at(e.rate_relay, i)) << ','
        << csv_num(at(e.rate_bob, i)) << ',' << csv_num(at(e.rate_eve, i)) << ',';
    // The power of the move into this slot's point (flown_path(): a fixed start is point 0). A free
    // start's first slot has no move into it: empty. The move from the last slot to a fixed end
    // is in summary.json's totals only.
    if (scenario.start || i > 0) out << csv_num(at(e.move_power_w, scenario.start ? i : i - 1));
    out << '\n';
  }
  return out.str();
}

std::string format_iterates_csv(const Scenario&, const SolveResult& result) {
  std::ostringstream os;
  os << "iterate,outer,inner,stage,n,x_m,y_m,source_power_w,relay_power_w\n";
  for (size_t i = 0; i < result.iterate_plans.size() && i < result.history.size(); ++i) {
    const Plan& p = result.iterate_plans[i];
    const IterateRecord& h = result.history[i];
    for (int n = 0; n < p.slots(); ++n)
      os << i << ',' << h.outer << ',' << h.inner << ',' << h.stage << ',' << (n + 1) << ',' << csv_num(p.x_m[n]) << ','
         << csv_num(p.y_m[n]) << ',' << csv_num(p.source_power_w[n]) << ',' << csv_num(p.relay_power_w[n]) << '\n';
  }
  return os.str();
}

std::string format_history_csv(const SolveResult& result) {
  std::ostringstream out;
  out << "outer,inner,stage,secrecy_rate_bits_per_hz,avg_secrecy_rate_bps_hz,max_violation,feasible,"
         "ipopt_iterations,elapsed_s\n";
  for (const IterateRecord& r : result.history) {
    out << r.outer << ',' << r.inner << ',' << csv_field(r.stage) << ',' << csv_num(r.secrecy_rate_bits_per_hz)
        << ',' << csv_num(r.avg_secrecy_rate_bps_hz) << ',' << csv_num(r.max_violation) << ','
        << (r.feasible ? 1 : 0) << ',' << r.ipopt_iterations << ',' << csv_num(r.elapsed_s) << '\n';
  }
  return out.str();
}

bool has_reference(const Scenario& scenario, const SolveResult& result) {
  return result.plan.slots() == scenario.slots() && result.plan.slots() >= 1;
}

std::string format_reference_csv(const Scenario& scenario, const SolveResult& result) {
  const FlightReference reference(scenario, result.plan);
  return format_reference_csv(sample_reference(scenario, reference));
}

std::string format_summary_json(const Scenario& scenario, const SolveResult& result, const std::string& mode_name,
                                const JsonFields& extra) {
  const Evaluation& e = result.evaluation;
  const Violations& v = e.violations;
  std::vector<std::pair<std::string, std::string>> kv;
  auto add = [&](const std::string& k, const std::string& val) { kv.emplace_back(k, val); };
  auto boolean = [](bool b) { return std::string(b ? "true" : "false"); };

  add("mode", json_string(mode_name));
  add("objective", json_string(objective_name(scenario.objective)));
  add("status", json_string(to_string(result.status)));
  add("message", json_string(result.message));
  add("success", boolean(result.success()));
  add("feasible", boolean(e.feasible));
  add("avg_secrecy_rate_bps_hz", json_number(e.avg_secrecy_rate_bps_hz));
  add("secrecy_rate_bits_per_hz", json_number(e.secrecy_rate_bits_per_hz));
  add("secrecy_bits", scenario.bandwidth_hz ? json_number(e.secrecy_bits) : "null");
  add("bandwidth_hz", scenario.bandwidth_hz ? json_number(*scenario.bandwidth_hz) : "null");
  // Propulsion (model/propulsion.h) over the flown path; null where undefined (propulsion_note).
  const PropulsionModel& propulsion = scenario.vehicle.propulsion;
  add("propulsion", json_string(propulsion_name(propulsion.kind)));
  add("propulsion_energy_j", json_number(e.propulsion_energy_j));
  add("mean_propulsion_power_w", json_number(e.mean_propulsion_power_w));
  add("peak_propulsion_power_w", json_number(e.peak_propulsion_power_w));
  add("hover_power_w", json_number(propulsion.hover_power_w()));
  add("secrecy_bits_per_hz_per_joule", json_number(e.secrecy_bits_per_hz_per_joule));
  add("secrecy_bits_per_joule",
      scenario.bandwidth_hz ? json_number(e.secrecy_bits_per_hz_per_joule * *scenario.bandwidth_hz) : "null");
  add("propulsion_note", json_string(e.propulsion_note));
  if (scenario.has_eve_uncertainty()) {  // each eve's rate at its disk's worst case, per slot
    add("avg_guaranteed_secrecy_rate_bps_hz", json_number(e.avg_guaranteed_secrecy_rate_bps_hz));
    add("guaranteed_secrecy_rate_bits_per_hz", json_number(e.guaranteed_secrecy_rate_bits_per_hz));
    add("guaranteed_secrecy_bits_per_hz_per_joule", json_number(e.guaranteed_secrecy_bits_per_hz_per_joule));
    std::string radii = "[";
    for (size_t k = 0; k < scenario.eves.size(); ++k) radii += (k ? ", " : "") + json_number(scenario.eve_radius_m(k));
    add("eve_uncertainty_m", radii + "]");
  }
  add("max_violation", json_number(e.max_violation));
  // The family with the largest violation; "none" when nothing is violated at all.
  add("worst_constraint", json_string(v.max() > 0.0 ? v.worst() : "none"));
  // One entry per constraint family (families/registry.h), then each family's physical measure.
  std::ostringstream viol;
  const auto& list = families();
  for (size_t i = 0; i < list.size(); ++i) viol << (i ? ", \"" : "{\"") << list[i]->name() << "\": " << json_number(v[i]);
  viol << "}";
  add("violations", viol.str());
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i]->measure_name()) add(list[i]->measure_name(), json_number(i < e.measures.size() ? e.measures[i] : 0.0));
  add("no_fly_zones", std::to_string(scenario.no_fly_zones.size()));
  add("feasibility_tolerance", json_number(kFeasibilityTolerance));
  add("iterations", std::to_string(result.iterations));
  add("ipopt_iterations", std::to_string(result.ipopt_iterations));
  add("solve_time_s", json_number(result.solve_time_s));
  add("history_rows", std::to_string(result.history.size()));
  if (result.history.empty()) {
    add("initial_avg_secrecy_rate_bps_hz", "null");
    add("initial_secrecy_rate_bits_per_hz", "null");
    add("initial_feasible", "null");
  } else {
    const IterateRecord& first = result.history.front();
    add("initial_avg_secrecy_rate_bps_hz", json_number(first.avg_secrecy_rate_bps_hz));
    add("initial_secrecy_rate_bits_per_hz", json_number(first.secrecy_rate_bits_per_hz));
    add("initial_feasible", boolean(first.feasible));
  }
  add("N", std::to_string(scenario.slots()));
  add("slot_s", json_number(scenario.slot_s));
  add("horizon_s", json_number(scenario.horizon_s));
  add("eves", std::to_string(scenario.eves.size()));
  add("free_start", boolean(!scenario.start.has_value()));
  add("free_end", boolean(!scenario.end.has_value()));
  if (has_reference(scenario, result)) {  // the flight reference (flight/reference.h)
    const FlightReference reference(scenario, result.plan);
    const ReferenceReport r = report_reference(scenario, result.plan, reference, sample_reference(scenario, reference),
                                               e.avg_secrecy_rate_bps_hz);
    add("reference_duration_s", json_number(r.duration_s));
    add("reference_samples", std::to_string(r.samples));
    add("setpoint_rate_hz", json_number(scenario.vehicle.setpoint_rate_hz));
    add("reference_worst_speed_mps", json_number(r.worst_speed_mps));
    add("reference_worst_accel_mps2", json_number(r.worst_accel_mps2));
    add("reference_worst_yaw_rate_radps", json_number(r.worst_yaw_rate_radps));
    add("reference_start_speed_mps", json_number(r.start_speed_mps));
    add("reference_max_deviation_m", json_number(r.max_deviation_m));
    add("reference_avg_secrecy_rate_bps_hz", json_number(r.avg_secrecy_rate_bps_hz));
    add("reference_secrecy_ratio", json_number(r.secrecy_ratio));
  }
  kv.insert(kv.end(), extra.begin(), extra.end());

  std::string out = "{\n";
  for (std::size_t i = 0; i < kv.size(); ++i) {
    out += "  " + json_string(kv[i].first) + ": " + kv[i].second + (i + 1 < kv.size() ? ",\n" : "\n");
  }
  return out + "}\n";
}

namespace {

// Every name write_outputs() may write; a directory holding anything else is not replaced.
// flown.csv and flight.json are relay_fly's (a flight of the plan; stale once the plan is replaced).
const char* const kOutputNames[] = {"plan.csv",      "history.csv", "summary.json", "iterates.csv",
                                    "reference.csv", "flown.csv",   "flight.json",  "scenario.yaml"};

bool is_output_name(const std::string& name) {
  for (const char* n : kOutputNames)
    if (name == n) return true;
  return false;
}

// The directory as a path whose last component names it (no trailing "/" or "."), symlinks resolved.
fs::path target_directory(const std::string& dir) {
  std::error_code ec;
  const fs::path given(dir.empty() ? "." : dir);
  if (fs::is_symlink(fs::symlink_status(given, ec)) && !fs::exists(given, ec))
    throw OutputError("'" + given.string() + "' is a symbolic link to '" + fs::read_symlink(given, ec).string() +
                      "', which does not exist; give an existing directory or a path that does not exist yet");
  fs::path p = fs::exists(given, ec) ? fs::canonical(given, ec) : fs::absolute(given, ec).lexically_normal();
  if (ec) throw OutputError("cannot resolve output directory '" + given.string() + "' (" + ec.message() + ")");
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

// The directory is swapped for a new one on every run, so it must not be the shell's own
// directory or one holding it: the shell would be left in the deleted old directory.
void refuse_working_directory(const fs::path& root) {
  std::error_code ec;
  const fs::path cwd = fs::canonical(fs::current_path(ec), ec);
  if (ec || !fs::exists(root, ec)) return;
  const fs::path real_root = fs::canonical(root, ec);
  if (ec) return;
  auto r = real_root.begin();
  auto c = cwd.begin();
  for (; r != real_root.end() && c != cwd.end() && *r == *c; ++r, ++c) {
  }
  if (r == real_root.end())
    throw OutputError("'" + root.string() + "' is the current directory or holds it (" + cwd.string() +
                      "); relay_plan replaces the output directory on every run, so give a subdirectory "
                      "(e.g. --out results)");
}

// Refuses to replace a directory that holds anything but the outputs of an earlier run.
void check_replaceable(const fs::path& root) {
  std::error_code ec;
  if (!fs::exists(root, ec)) return;
  if (!fs::is_directory(root, ec)) throw OutputError("cannot create output directory '" + root.string() + "' (a file is in the way)");
  for (const fs::directory_entry& e : fs::directory_iterator(root, ec)) {
    const std::string name = e.path().filename().string();
    if (!is_output_name(name) || !e.is_regular_file(ec))
      throw OutputError("cannot write '" + root.string() + "': it holds '" + name +
                        "', which is not an output of relay_plan; the whole directory is replaced on every run, "
                        "so choose an empty directory or one relay_plan wrote");
  }
  if (ec) throw OutputError("cannot read output directory '" + root.string() + "' (" + ec.message() + ")");
  refuse_working_directory(root);
}

// A new, empty sibling directory of `root` (same file system, so a rename can swap them). When
// root exists, the new one gets root's mode (setgid and sticky bits too), owner and group, so the
// swap keeps them; `same_attributes` is false when that is impossible (not our directory, or it
// carries ACLs or other extended attributes we do not copy): the caller then writes in place.
fs::path make_staging_directory(const fs::path& root, bool& same_attributes) {
  static std::atomic<unsigned> counter{0};
  struct stat old {};
  const bool replacing = ::stat(root.c_str(), &old) == 0;
  fs::path p;
  for (int attempt = 0;; ++attempt) {
    if (attempt == 100) throw OutputError("cannot create a staging directory beside '" + root.string() + "'");
    p = root.parent_path() / ("." + root.filename().string() + ".tmp-" + std::to_string(static_cast<long>(::getpid())) +
                              "-" + std::to_string(counter++));
    // A new DIR: the umask applies, as for create_directories. Else private until root's mode is set.
    if (::mkdir(p.c_str(), replacing ? 0700 : 0777) == 0) break;
    if (errno != EEXIST) throw OutputError("cannot create '" + p.string() + "' (" + std::strerror(errno) + ")");
  }
  same_attributes = true;
  if (!replacing) return p;
  // chown first: it clears the setgid bit, which chmod then sets.
  same_attributes = ::listxattr(root.c_str(), nullptr, 0) <= 0 && ::chown(p.c_str(), old.st_uid, old.st_gid) == 0 &&
                    ::chmod(p.c_str(), old.st_mode & 07777) == 0;
  struct stat now {};
  same_attributes = same_attributes && ::stat(p.c_str(), &now) == 0 && now.st_uid == old.st_uid &&
                    now.st_gid == old.st_gid && (now.st_mode & 07777) == (old.st_mode & 07777);
  return p;
}

// Removes a staging directory: only the output names (never anything else a user put there).
void remove_staging(const fs::path& dir) {
  std::error_code ignore;
  for (const char* n : kOutputNames) fs::remove(dir / n, ignore);
  fs::remove(dir, ignore);  // fails, harmlessly, if something else is inside
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out << text;
  if (out) out.flush();
  out.close();
  if (!out) throw OutputError("cannot write '" + path.string() + "'");
}

// Puts `staged` in the place of `root` in one step: a plain rename when root does not exist,
// else renameat2(RENAME_EXCHANGE), after which `staged` holds the old set. Returns false when
// the file system cannot exchange (then nothing has changed).
bool swap_in(const fs::path& staged, const fs::path& root) {
  if (::rename(staged.c_str(), root.c_str()) == 0) return true;  // root absent or an empty directory
  if (errno != EEXIST && errno != ENOTEMPTY && errno != EISDIR)
    throw OutputError("cannot rename '" + staged.string() + "' to '" + root.string() + "' (" + std::strerror(errno) + ")");
  if (::renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, root.c_str(), RENAME_EXCHANGE) == 0) return true;
  if (errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP) return false;
  throw OutputError("cannot swap '" + staged.string() + "' with '" + root.string() + "' (" + std::strerror(errno) + ")");
}

// The nearest existing directory at or above `p` (where write_outputs() will create things).
fs::path existing_ancestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  return p;
}

// What write_outputs() needs of the file system, tried for real (a staging directory made and
// removed; root written into when it exists): read-only mounts and missing permissions fail here.
void probe_writable(const fs::path& root) {
  std::error_code ec;
  const fs::path parent = root.parent_path();
  if (!fs::exists(parent, ec)) {
    const fs::path up = existing_ancestor(parent);
    if (!fs::is_directory(up, ec))
      throw OutputError("cannot create output directory '" + root.string() + "': '" + up.string() + "' is not a directory");
    if (::access(up.c_str(), W_OK | X_OK) != 0)
      throw OutputError("cannot create output directory '" + root.string() + "' under '" + up.string() + "' (" +
                        std::strerror(errno) + ")");
    return;
  }
  bool same_attributes = false;
  const fs::path staged = make_staging_directory(root, same_attributes);
  remove_staging(staged);
  if (fs::exists(root, ec) && !same_attributes && ::access(root.c_str(), W_OK | X_OK) != 0)
    throw OutputError("cannot write into '" + root.string() + "' (" + std::strerror(errno) + ")");
}

}  // namespace

void check_output_directory(const std::string& dir) {
  const fs::path root = target_directory(dir);
  check_replaceable(root);
  probe_writable(root);
}

void write_outputs(const std::string& dir, const Scenario& scenario, const SolveResult& result,
                   const std::string& mode_name, const JsonFields& extra_summary, const std::string& scenario_yaml) {
  // Format everything first: a throw here writes nothing.
  std::vector<std::pair<std::string, std::string>> files = {
      {"plan.csv", format_plan_csv(scenario, result)},
      {"history.csv", format_history_csv(result)},
      {"summary.json", format_summary_json(scenario, result, mode_name, extra_summary)},
  };
  if (!result.iterate_plans.empty()) files.emplace_back("iterates.csv", format_iterates_csv(scenario, result));
  if (has_reference(scenario, result)) files.emplace_back("reference.csv", format_reference_csv(scenario, result));
  if (!scenario_yaml.empty()) files.emplace_back("scenario.yaml", scenario_yaml);

  const fs::path root = target_directory(dir);
  check_replaceable(root);
  std::error_code ec;
  fs::create_directories(root.parent_path(), ec);
  if (!fs::is_directory(root.parent_path()))
    throw OutputError("cannot create output directory '" + root.string() + "'" + (ec ? " (" + ec.message() + ")" : ""));

  // The whole set is written into a staging directory and swapped in at once: a reader of DIR
  // sees the old set or the new one, never a mix, and files of earlier runs that this run does
  // not write (iterates.csv) go with the old set.
  bool same_attributes = false;
  const fs::path staged = make_staging_directory(root, same_attributes);
  try {
    for (const auto& f : files) write_file(staged / f.first, f.second);
    // Without root's attributes on the staged directory a swap would change DIR's mode, owner or
    // group: then the files move into DIR instead, DIR itself stays.
    if (!same_attributes || !swap_in(staged, root)) {
      // No RENAME_EXCHANGE on this file system, or DIR's attributes could not be copied: rename
      // file by file (each file whole, the set not atomic), then drop the names this run did not write.
      fs::create_directories(root);
      for (const auto& f : files) fs::rename(staged / f.first, root / f.first);
      for (const char* n : kOutputNames) {
        bool written = false;
        for (const auto& f : files) written = written || f.first == n;
        if (!written) fs::remove(root / n);
      }
    }
  } catch (const fs::filesystem_error& e) {
    remove_staging(staged);
    throw OutputError(std::string("cannot write outputs: ") + e.what());
  } catch (...) {
    remove_staging(staged);
    throw;
  }
  remove_staging(staged);  // the old set, after an exchange
}

}  // namespace uav_relay_planner
