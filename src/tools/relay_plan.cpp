// relay_plan: plan a secure UAV relay mission from a YAML scenario.
//
//   relay_plan --config FILE.yaml [--out DIR] [--mode MODE] [--set key=value ...] [--quiet]
//              [--resume OLD_OUT_DIR --at T_S]
//   (relay_plan --help lists the modes, from the mode table)
//   relay_plan --evaluate PLAN_DIR --config FILE.yaml [--samples K] [--seed S] [--set key=value ...]
//
// Exit codes: 0 = feasible plan, 1 = no feasible plan / solver trouble (outputs still written),
// 2 = bad input or usage, 3 = unexpected error (e.g. outputs could not be written),
// 130 = interrupted by SIGINT (128 + 2, as a shell reports it; outputs untouched).
#include <cerrno>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli_args.h"
#include "uav_relay_planner/families/registry.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/io/scenario_schema.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/propulsion.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/planner.h"
#include "uav_relay_planner/replan/splice.h"
#include "uav_relay_planner/robust_report.h"

namespace urp = uav_relay_planner;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
// The first SIGINT asks the solve to stop (OMPL and Ipopt poll it); a second one kills at once.
void on_sigint(int) {
  g_interrupted = 1;
  std::signal(SIGINT, SIG_DFL);
}
constexpr int kExitInterrupted = 130;
// --evaluate writes nothing, so its first SIGINT ends the process at once (write and _exit are
// async-signal-safe), wherever the evaluation is: the Monte Carlo loop polls nothing.
void on_sigint_evaluate(int) {
  static const char msg[] = "relay_plan: interrupted (--evaluate); nothing was written\n";
  const ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)ignored;
  ::_exit(kExitInterrupted);
}
// Monte Carlo draws of --evaluate: each costs a whole evaluation (about 0.08 s at N = 20000 with
// 16 uncertain eves, README "Limits"), so 1e5 is about 2 h there and 2 s at the paper's N = 200.
constexpr long long kMaxSamples = 100000;

// The mode list and help come from the mode table (modes/mode_table.h).
std::string usage() {
  std::string modes;
  for (const urp::ModeInfo& m : urp::mode_table())
    modes += "                  " + std::string(m.name) + (m.is_default ? " (default)" : "") + ": " + m.help + "\n";
  return "usage: relay_plan --config FILE.yaml [--out DIR] [--mode " + urp::mode_names("|") + "]\n"
         "                  [--set key=value ...] [--starts K] [--quiet] [--save-iterates]\n"
         "                  [--resume OLD_OUT_DIR --at T_S]\n"
         "       relay_plan --evaluate PLAN_DIR --config FILE.yaml [--samples K] [--seed S] [--set ...]\n"
         "       relay_plan --list-modes | --list-keys\n"
         "\n"
         "Plans the UAV relay's trajectory and power for maximum secrecy rate. With --evaluate it plans\n"
         "nothing: it re-evaluates PLAN_DIR/plan.csv against the scenario of FILE.yaml (other eves,\n"
         "uncertainty disks, zones) and prints the nominal and guaranteed rates, the worst case for\n"
         "eves that stay at one point, a Monte Carlo summary and every constraint.\n"
         "\n"
         "  --config FILE   scenario YAML (see config/paper.yaml)\n"
         "  --out DIR       write DIR/plan.csv, DIR/history.csv, DIR/summary.json and DIR/scenario.yaml\n"
         "                  (every key of the scenario planned: --config DIR/scenario.yaml plans it\n"
         "                  again). DIR is created; an existing DIR keeps its mode, owner and group;\n"
         "                  not the current directory\n"
         "  --mode MODE     one of\n" +
         modes +
         "  --set KEY=VAL   override a YAML key; KEY may be dotted (solver.max_outer_iterations=5),\n"
         "                  VAL is YAML (start=null, eves=[[1000,100,0]]); repeatable\n"
         "  --quiet         no progress lines on stderr\n"
         "  --save-iterates keep every iterate's plan in DIR/iterates.csv (for figures)\n"
         "  --starts K      try K initial plans, keep the best (= --set solver.starts=K; default 2\n"
         "                  with both endpoints free, else 1)\n"
         "  --resume DIR    replan a mission under way: the slots of DIR/plan.csv that end at or\n"
         "                  before --at T_S seconds are kept, the rest is planned on --config from\n"
         "                  the state there; the outputs hold the whole mission\n"
         "  --at T_S        the splice time [s] (with --resume)\n"
         "  --evaluate DIR  re-evaluate DIR/plan.csv (see above)\n"
         "  --samples K     Monte Carlo draws for --evaluate (default 1000, at most 100000)\n"
         "  --seed S        Monte Carlo seed for --evaluate (default 1)\n"
         "  --list-modes    print the mode table (Markdown, as in the README) and exit\n"
         "  --list-keys     print every scenario key: type, unit, default, rule (Markdown, as in the\n"
         "                  README) and exit\n"
         "  -h, --help      this help\n"
         "\n"
         "Exit status: 0 feasible plan, 1 no feasible plan, 2 bad input, 3 other error,\n"
         "130 interrupted (SIGINT; the files in DIR are left as they were).\n";
}

struct Args {
  std::string config;
  std::string out;
  std::string mode = urp::to_string(urp::default_plan_mode());
  std::vector<std::string> overrides;
  bool quiet = false;
  bool save_iterates = false;
  bool out_given = false;
  bool mode_given = false;
  bool starts_given = false;
  std::string resume;  // old output directory, empty = a fresh plan
  std::string at;      // splice time [s], as given
  std::string evaluate;  // plan directory to re-evaluate; empty = plan
  urp::RobustReportOptions report;
};

// One line and a pointer to --help: the whole usage text would bury the message.
[[noreturn]] void usage_error(const std::string& msg) {
  std::cerr << "relay_plan: " << msg << " (see relay_plan --help)\n";
  std::exit(2);
}

long long parse_integer(const std::string& option, const std::string& text, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    usage_error(option + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got '" +
                text + "')");
  return v;
}

Args parse_args(int argc, char** argv) {
  Args a;
  uav_relay_planner::cli::FlagCursor cursor(argc, argv, [](const std::string& flag) { usage_error("option " + flag + " needs a value"); });
  while (cursor.next()) {
    const std::string arg = cursor.flag();
    const bool has_inline = cursor.has_inline();
    auto take = [&] { return cursor.value(); };
    if (arg == "-h" || arg == "--help") {
      std::cout << usage();
      std::exit(0);
    } else if (arg == "--list-modes" && !has_inline) {
      std::cout << urp::mode_table_markdown();
      std::exit(0);
    } else if (arg == "--list-keys" && !has_inline) {
      std::cout << urp::schema_markdown();
      std::exit(0);
    } else if (arg == "--config") {
      a.config = take();
    } else if (arg == "--out") {
      a.out = take();
      a.out_given = true;
    } else if (arg == "--mode") {
      a.mode = take();
      a.mode_given = true;
    } else if (arg == "--set") {
      a.overrides.push_back(take());
    } else if (arg == "--starts") {
      a.overrides.push_back("solver.starts=" + take());
      a.starts_given = true;
    } else if (arg == "--resume") {
      a.resume = take();
      if (a.resume.empty()) usage_error("--resume needs a non-empty directory");
    } else if (arg == "--at") {
      a.at = take();
    } else if (arg == "--evaluate") {
      a.evaluate = take();
      if (a.evaluate.empty()) usage_error("--evaluate needs a plan directory");
    } else if (arg == "--samples") {
      a.report.monte_carlo_samples = static_cast<int>(parse_integer("--samples", take(), 1, kMaxSamples));
    } else if (arg == "--seed") {
      a.report.seed = static_cast<unsigned>(parse_integer("--seed", take(), 0, 4294967295LL));
    } else if (arg == "--quiet" && !has_inline) {
      a.quiet = true;
    } else if (arg == "--save-iterates" && !has_inline) {
      a.save_iterates = true;
    } else {
      usage_error("unknown argument '" + cursor.raw() + "'");
    }
  }
  if (a.config.empty()) usage_error("--config FILE.yaml is required");
  if (a.out_given && a.out.empty()) usage_error("--out needs a non-empty directory");
  if (!a.resume.empty() && a.at.empty()) usage_error("--resume needs --at T_S");
  if (a.resume.empty() && !a.at.empty()) usage_error("--at needs --resume OLD_OUT_DIR");
  if (!a.resume.empty() && !a.evaluate.empty()) usage_error("--resume and --evaluate do not go together");
  // --evaluate plans nothing and writes nothing: a planning option with it would be silently ignored.
  if (!a.evaluate.empty()) {
    if (a.out_given) usage_error("--evaluate writes nothing; --out does not go with it (it prints to stdout)");
    if (a.mode_given) usage_error("--evaluate plans nothing; --mode does not go with it");
    if (a.save_iterates) usage_error("--evaluate plans nothing; --save-iterates does not go with it");
    if (a.starts_given) usage_error("--evaluate plans nothing; --starts does not go with it");
  }
  return a;
}

}  // namespace

namespace {

const char* yes_no(bool b) { return b ? "yes" : "no"; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

// One line: "propulsion energy (rotary_wing, 201 moves): E J, mean W, peak W; hover W, Kx hovering
// as long; bits/Hz per J (bits/J)", or "undefined (why)" (model/propulsion.h).
std::string energy_line(const urp::Scenario& s, const urp::Evaluation& e) {
  const urp::PropulsionModel& m = s.vehicle.propulsion;
  std::string line = std::string("propulsion energy (") + urp::propulsion_name(m.kind) + ", " +
                     std::to_string(e.move_power_w.size()) + " moves): ";
  if (!e.propulsion_note.empty()) return line + "undefined (" + e.propulsion_note + ")";
  const double hover_w = m.hover_power_w();
  const double flight_s = static_cast<double>(e.move_power_w.size()) * s.slot_s;
  line += fmt("%.6g", e.propulsion_energy_j) + " J, mean " + fmt("%.4g", e.mean_propulsion_power_w) + " W, peak " +
          fmt("%.4g", e.peak_propulsion_power_w) + " W";
  if (std::isfinite(hover_w) && flight_s > 0.0)
    line += "; hover " + fmt("%.4g", hover_w) + " W, " + fmt("%.3f", e.propulsion_energy_j / (hover_w * flight_s)) +
            "x hovering as long";
  line += "; " + fmt("%.6g", e.secrecy_bits_per_hz_per_joule) + " secret bits/Hz per J";
  if (s.bandwidth_hz) line += " (" + fmt("%.6g", e.secrecy_bits_per_hz_per_joule * *s.bandwidth_hz) + " bits/J)";
  return line;
}

void print_summary(const urp::Scenario& s, const urp::SolveResult& r, const std::string& mode,
                   const std::string& out_dir) {
  const urp::Evaluation& e = r.evaluation;
  std::cout << "mode: " << mode << "   N: " << s.slots() << " slots of " << s.slot_s << " s   eves: "
            << s.eves.size() << "   endpoints: " << (s.start ? "start fixed" : "start free") << ", "
            << (s.end ? "end fixed" : "end free") << "\n";
  std::cout << "status: " << urp::to_string(r.status);
  if (!r.message.empty()) std::cout << " (" << r.message << ")";
  std::cout << "\n";
  std::cout << "feasible: " << yes_no(e.feasible) << "   max violation: " << fmt("%.3g", e.max_violation);
  if (e.max_violation > 0.0) std::cout << " (" << e.violations.worst() << ")";
  std::cout << "\n";
  std::cout << "average secrecy rate: " << fmt("%.6f", e.avg_secrecy_rate_bps_hz) << " bps/Hz";
  if (!r.history.empty()) {
    std::cout << "   (initial plan: " << fmt("%.6f", r.history.front().avg_secrecy_rate_bps_hz) << " bps/Hz, "
              << (r.history.front().feasible ? "feasible" : "infeasible") << ")";
  }
  std::cout << "\n";
  if (s.has_eve_uncertainty()) {
    std::cout << "guaranteed secrecy rate: " << fmt("%.6f", e.avg_guaranteed_secrecy_rate_bps_hz)
              << " bps/Hz (each eve at its disk point nearest the UAV, every slot)\n";
  }
  std::cout << "secrecy rate sum: " << fmt("%.6f", e.secrecy_rate_bits_per_hz) << " bits/Hz";
  if (s.bandwidth_hz) std::cout << "   secrecy bits: " << fmt("%.6g", e.secrecy_bits) << " (" << fmt("%.6g", *s.bandwidth_hz) << " Hz)";
  std::cout << "\n";
  std::cout << energy_line(s, e) << "\n";
  std::cout << "iterations: " << r.iterations << " outer, " << r.ipopt_iterations << " Ipopt   solve time: "
            << fmt("%.3f", r.solve_time_s) << " s\n";
  if (!out_dir.empty()) {
    std::cout << "outputs: " << out_dir << "/plan.csv, " << out_dir << "/history.csv, " << out_dir << "/reference.csv, " << out_dir
              << "/summary.json\n";
  }
}

// --resume DIR --at T_S: DIR/plan.csv is the old plan of the whole mission (--config's slots).
urp::ReplanResult resume(const Args& args, const urp::Scenario& scenario, const urp::PlannerOptions& options,
                         urp::PlanMode mode, const urp::ProgressCallback& progress) {
  char* end = nullptr;
  const double at_s = std::strtod(args.at.c_str(), &end);
  if (args.at.empty() || end != args.at.c_str() + args.at.size())
    throw urp::InputError("--at: must be a number of seconds (got '" + args.at + "')");
  const std::string path = (std::filesystem::path(args.resume) / "plan.csv").string();
  urp::Plan old;
  try {
    old = urp::read_plan_csv_file(path, scenario.slot_s);
  } catch (const urp::InputError& e) {
    throw urp::InputError(std::string("--resume: ") + e.what());
  }
  if (old.slots() != scenario.slots())
    throw urp::InputError("--resume: " + path + " has " + std::to_string(old.slots()) +
                          " slots, but --config plans N = " + std::to_string(scenario.slots()) +
                          " (the whole mission must keep horizon_s and slot_s)");
  const int kept = urp::kept_slots_at(scenario, at_s, "--at");
  return urp::replan(scenario, old, kept, options, mode, progress);
}

urp::JsonFields resume_summary(const urp::Scenario& scenario, const urp::ReplanResult& r) {
  auto num = [](double v) { return std::isfinite(v) ? urp::format_number(v, 17) : std::string("null"); };
  return {{"resumed_at_slot", std::to_string(r.kept_slots + 1)},
          {"resumed_at_s", num(r.kept_slots * scenario.slot_s)},
          {"replan_candidate", "\"" + r.chosen + "\""},
          {"old_plan_avg_secrecy_rate_bps_hz", num(r.old_plan.avg_secrecy_rate_bps_hz)},
          {"old_plan_avg_guaranteed_secrecy_rate_bps_hz", num(r.old_plan.avg_guaranteed_secrecy_rate_bps_hz)},
          {"old_plan_feasible", r.old_plan.feasible ? "true" : "false"}};
}

std::string xy(const urp::Vec3& p) { return "(" + fmt("%.2f", p.x()) + ", " + fmt("%.2f", p.y()) + ")"; }

// --evaluate: the plan in PLAN_DIR/plan.csv judged against the given scenario.
int run_evaluate(const Args& args) {
  // A Ctrl-C from here on ends the process at once (a SIGINT ignored on entry stays ignored).
  struct sigaction current {};
  if (::sigaction(SIGINT, nullptr, &current) == 0 && current.sa_handler != SIG_IGN) std::signal(SIGINT, on_sigint_evaluate);
  if (g_interrupted) return kExitInterrupted;  // before the handler was replaced
  urp::Scenario s;
  urp::PlannerOptions options;
  urp::Plan plan;
  urp::Evaluation e;
  try {
    urp::load_scenario_file(args.config, s, options, args.overrides);
    plan = urp::read_plan_csv_file((std::filesystem::path(args.evaluate) / "plan.csv").string());
    urp::validate(s, plan);  // a user's file: its N must match the scenario's, every value finite
    e = urp::evaluate(s, plan);
  } catch (const urp::InputError& err) {
    std::cerr << "relay_plan: error: " << err.what() << "\n";
    return 2;
  }
  const urp::FixedWorstCase fixed = urp::fixed_position_worst_case(s, plan, args.report);
  const urp::MonteCarloSummary mc = urp::monte_carlo_secrecy(s, plan, args.report);
  std::cout << "plan: " << args.evaluate << "/plan.csv   N: " << s.slots() << "   eves: " << s.eves.size() << "\n";
  for (size_t k = 0; k < s.eves.size(); ++k)
    std::cout << "eve " << k << ": estimate " << xy(s.eves[k]) << ", uncertainty radius " << fmt("%.6g", s.eve_radius_m(k))
              << " m\n";
  std::cout << "nominal secrecy rate: " << fmt("%.6f", e.avg_secrecy_rate_bps_hz) << " bps/Hz (eves at their estimates)\n";
  std::cout << "guaranteed secrecy rate: " << fmt("%.6f", e.avg_guaranteed_secrecy_rate_bps_hz)
            << " bps/Hz (every slot, each eve at its disk point nearest the UAV)\n";
  std::cout << "fixed-position worst case: " << fmt("%.6f", fixed.avg_secrecy_rate_bps_hz) << " bps/Hz with eves at";
  for (const urp::Vec3& p : fixed.eve_positions) std::cout << " " << xy(p);
  std::cout << " (" << fixed.evaluations << " evaluations)\n";
  std::cout << "monte carlo: " << mc.samples << " samples, seed " << mc.seed << ": mean " << fmt("%.6f", mc.mean_bps_hz)
            << ", p5 " << fmt("%.6f", mc.p5_bps_hz) << ", p50 " << fmt("%.6f", mc.p50_bps_hz) << ", min "
            << fmt("%.6f", mc.min_bps_hz) << ", max " << fmt("%.6f", mc.max_bps_hz) << " bps/Hz\n";
  std::cout << energy_line(s, e) << "\n";
  const urp::Violations& v = e.violations;
  std::cout << "feasible: " << yes_no(e.feasible) << "   max violation: " << fmt("%.3g", e.max_violation)
            << " (tolerance " << fmt("%.0e", urp::kFeasibilityTolerance) << ")\n";
  for (size_t i = 0; i < v.size(); ++i) std::cout << "  " << urp::families()[i]->name() << ": " << fmt("%.3g", v[i]) << "\n";
  return e.feasible ? 0 : 1;
}

// From the start, so a Ctrl-C while the scenario loads is honoured too. A SIGINT ignored on entry
// (a background job of a non-interactive shell) stays ignored, as is the convention.
void install_sigint_handler() {
  struct sigaction old {};
  if (::sigaction(SIGINT, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) return;
  std::signal(SIGINT, on_sigint);
}

int run(int argc, char** argv) {
  install_sigint_handler();
  const Args args = parse_args(argc, argv);
  if (!args.evaluate.empty()) return run_evaluate(args);

  urp::Scenario scenario;
  urp::PlannerOptions options;
  urp::PlanMode mode;
  try {
    mode = urp::parse_plan_mode(args.mode);
    urp::load_scenario_file(args.config, scenario, options, args.overrides);
    options.keep_iterate_plans = args.save_iterates;
    if (!args.out.empty()) {
      std::error_code ec;
      if (std::filesystem::exists(args.out, ec) && !std::filesystem::is_directory(args.out, ec)) {
        throw urp::InputError("--out: '" + args.out + "' exists and is not a directory");
      }
      urp::check_output_directory(args.out);  // before the solve, not after it
    }
  } catch (const urp::OutputError& e) {
    std::cerr << "relay_plan: error: --out: " << e.what() << "\n";
    return 2;
  } catch (const urp::InputError& e) {
    std::cerr << "relay_plan: error: " << e.what() << "\n";
    return 2;
  }

  if (g_interrupted) return kExitInterrupted;  // Ctrl-C while loading
  options.stop_requested = [] { return g_interrupted != 0; };
  urp::ProgressCallback progress = [&](const urp::IterateRecord& rec) {
    if (!args.quiet) {
      // The member last: in mode best the rows of every portfolio member (and ladder rung) interleave.
      std::fprintf(stderr, "[outer %3d inner %3d] %-10s avg %.6f bps/Hz  feasible %-3s  viol %.2e  %.3f s  %s\n",
                   rec.outer, rec.inner, rec.stage.c_str(), rec.avg_secrecy_rate_bps_hz, yes_no(rec.feasible),
                   rec.max_violation, rec.elapsed_s, rec.member.c_str());
    }
    return g_interrupted == 0;
  };

  urp::SolveResult result;
  urp::JsonFields resume_fields;
  try {
    if (args.resume.empty()) {
      result = urp::plan_relay(scenario, options, mode, progress);
    } else {
      const urp::ReplanResult r = resume(args, scenario, options, mode, progress);
      result = r.mission;
      resume_fields = resume_summary(scenario, r);
    }
  } catch (const urp::InputError& e) {
    std::cerr << "relay_plan: error: " << e.what() << "\n";
    return 2;
  }

  if (g_interrupted) {
    // An interrupted run writes nothing: the files of an earlier (maybe converged) run stay.
    std::cerr << "relay_plan: interrupted (" << urp::to_string(result.status) << " after "
              << fmt("%.3f", result.solve_time_s) << " s); outputs left untouched\n";
    return kExitInterrupted;
  }
  const std::string mode_name = urp::to_string(mode);
  if (!args.out.empty())
    urp::write_outputs(args.out, urp::scenario_for_mode(scenario, mode), result, mode_name, resume_fields,
                       urp::to_yaml(scenario, options));
  print_summary(urp::scenario_for_mode(scenario, mode), result, mode_name, args.out);
  return result.success() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "relay_plan: error: " << e.what() << "\n";
    return 3;
  } catch (...) {
    std::cerr << "relay_plan: error: unknown exception\n";
    return 3;
  }
}
