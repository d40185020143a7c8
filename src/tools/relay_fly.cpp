// relay_fly: fly a plan with a simulated vehicle in wind and compare the secrecy it realizes with
// the plan's (flight/vehicle_sim.h).
//
//   relay_fly --config SCENARIO.yaml --plan DIR [--wind-mps VX,VY] [--gust-mps G] [--seed S]
//             [--noise-m SIGMA] [--set key=value ...] [--out DIR] [--closed-loop-* ...]
//
// Exit codes: 0 = flown, 2 = bad input or usage (one line naming the flag), 3 = unexpected error
// (e.g. the outputs could not be written).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include "cli_args.h"
#include "uav_relay_planner/flight/closed_loop.h"
#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/io/output_io.h"
#include "uav_relay_planner/io/plan_csv.h"
#include "uav_relay_planner/io/scenario_io.h"
#include "uav_relay_planner/model/format.h"
#include "uav_relay_planner/model/input_error.h"
#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"

namespace urp = uav_relay_planner;
namespace fs = std::filesystem;

namespace {

std::string usage() {
  return "usage: relay_fly --config SCENARIO.yaml --plan DIR [--wind-mps VX,VY] [--gust-mps G] [--seed S]\n"
         "                 [--noise-m SIGMA] [--set key=value ...] [--out DIR] [--upset-at-s T --upset-m DX,DY]\n"
         "                 [--closed-loop-error-m E] [--closed-loop-shortfall B] [--closed-loop-lead-s L]\n"
         "                 [--closed-loop-holdoff-s H] [--closed-loop-mode MODE]\n"
         "\n"
         "Flies DIR/plan.csv (written by relay_plan --out DIR for the same scenario) with a simulated\n"
         "vehicle that tracks the plan's flight reference in wind, and reports the secrecy its actual\n"
         "positions realize beside the plan's.\n"
         "\n"
         "  --config FILE     scenario YAML the plan was made for (its N must match the plan's)\n"
         "  --plan DIR        directory holding plan.csv\n"
         "  --wind-mps VX,VY  mean wind [m/s] (default 0,0)\n"
         "  --gust-mps G      gust standard deviation per axis [m/s], >= 0 (default 0)\n"
         "  --seed S          seed of the gusts and the noise, 0..4294967295 (default 1)\n"
         "  --noise-m SIGMA   std of the noise on the measured position [m], >= 0 (default 0)\n"
         "  --set KEY=VAL     override a scenario key, as relay_plan --set; repeatable\n"
         "  --out DIR         write DIR/flown.csv and DIR/flight.json (DIR is created)\n"
         "  --upset-at-s T    displace the vehicle at mission time T [s] (a gust front, an avoidance\n"
         "  --upset-m DX,DY   manoeuvre) by (DX, DY) m, its velocity kept; both or neither\n"
         "  --closed-loop-error-m E   close the loop (planner_node's rules, flight/closed_loop.h): a\n"
         "                    vehicle farther than E m from its reference gets the rest of the mission\n"
         "                    planned from its actual state; > 0 (default: open loop)\n"
         "  --closed-loop-shortfall B  also when Bob's shortfall since the running plan passes B bits/Hz\n"
         "                    (> 0; default 0 = not)\n"
         "  --closed-loop-lead-s L     trigger to the segment's start [s], >= 0 (default 1)\n"
         "  --closed-loop-holdoff-s H  mission seconds between triggers, >= 0 (default 20)\n"
         "  --closed-loop-mode MODE    the segments' planner: ao (default), trajectory, power, joint, best;\n"
         "                    its options are the config's\n"
         "  -h, --help        this help\n"
         "\n"
         "Exit status: 0 flown, 2 bad input, 3 other error.\n";
}

// One line naming the flag and the rule.
[[noreturn]] void flag_error(const std::string& flag, const std::string& rule) {
  std::cerr << "relay_fly: error: " << flag << ": " << rule << "\n";
  std::exit(2);
}

double parse_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    flag_error(flag, "must be a finite number (got '" + text + "')");
  return v;
}

struct Args {
  std::string config;
  std::string plan;
  std::string out;
  std::vector<std::string> overrides;
  urp::WindParams wind;
  double upset_at_s = -1.0;           // --upset-at-s: none by default
  urp::Vec2 upset_m = urp::Vec2::Zero();
  bool closed_loop = false;           // any --closed-loop-* flag given with a positive trigger
  urp::ClosedLoopOptions loop;
};

Args parse_args(int argc, char** argv) {
  Args a;
  bool shortfall_set = false;
  uav_relay_planner::cli::FlagCursor cursor(argc, argv, [](const std::string& flag) { flag_error(flag, "needs a value"); });
  while (cursor.next()) {
    const std::string arg = cursor.flag();
    const bool has_inline = cursor.has_inline();
    auto take = [&] { return cursor.value(); };
    if ((arg == "-h" || arg == "--help") && !has_inline) {
      std::cout << usage();
      std::exit(0);
    } else if (arg == "--config") {
      a.config = take();
      if (a.config.empty()) flag_error(arg, "needs a non-empty file name");
    } else if (arg == "--plan") {
      a.plan = take();
      if (a.plan.empty()) flag_error(arg, "needs a non-empty directory");
    } else if (arg == "--out") {
      a.out = take();
      if (a.out.empty()) flag_error(arg, "needs a non-empty directory");
    } else if (arg == "--set") {
      a.overrides.push_back(take());
    } else if (arg == "--wind-mps") {
      const std::string text = take();
      const auto comma = text.find(',');
      if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
        flag_error(arg, "must be VX,VY: two numbers separated by a comma (got '" + text + "')");
      a.wind.mean_mps = urp::Vec2(parse_number(arg, text.substr(0, comma)), parse_number(arg, text.substr(comma + 1)));
    } else if (arg == "--gust-mps") {
      a.wind.gust_mps = parse_number(arg, take());
      if (a.wind.gust_mps < 0.0) flag_error(arg, "must be >= 0 (got " + urp::format_number(a.wind.gust_mps) + ")");
    } else if (arg == "--noise-m") {
      a.wind.position_noise_m = parse_number(arg, take());
      if (a.wind.position_noise_m < 0.0)
        flag_error(arg, "must be >= 0 (got " + urp::format_number(a.wind.position_noise_m) + ")");
    } else if (arg == "--seed") {
      const std::string text = take();
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE || v < 0 || v > 4294967295LL)
        flag_error(arg, "must be an integer in [0, 4294967295] (got '" + text + "')");
      a.wind.seed = static_cast<std::uint32_t>(v);
    } else if (arg == "--upset-at-s") {
      a.upset_at_s = parse_number(arg, take());
      if (a.upset_at_s < 0.0) flag_error(arg, "must be >= 0 (got " + urp::format_number(a.upset_at_s) + ")");
    } else if (arg == "--upset-m") {
      const std::string text = take();
      const auto comma = text.find(',');
      if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
        flag_error(arg, "must be DX,DY: two numbers separated by a comma (got '" + text + "')");
      a.upset_m = urp::Vec2(parse_number(arg, text.substr(0, comma)), parse_number(arg, text.substr(comma + 1)));
    } else if (arg == "--closed-loop-error-m" || arg == "--closed-loop-shortfall") {
      const double v = parse_number(arg, take());
      if (v <= 0.0) flag_error(arg, "must be > 0 (got " + urp::format_number(v) + ")");
      (arg == "--closed-loop-error-m" ? a.loop.tracking_error_m : a.loop.shortfall_bits_per_hz) = v;
      if (arg == "--closed-loop-error-m") a.closed_loop = true;
      if (arg == "--closed-loop-shortfall") shortfall_set = true;
    } else if (arg == "--closed-loop-lead-s" || arg == "--closed-loop-holdoff-s") {
      const double v = parse_number(arg, take());
      if (v < 0.0) flag_error(arg, "must be >= 0 (got " + urp::format_number(v) + ")");
      (arg == "--closed-loop-lead-s" ? a.loop.lead_time_s : a.loop.holdoff_s) = v;
    } else if (arg == "--closed-loop-mode") {
      const std::string text = take();
      try {
        a.loop.mode = urp::parse_plan_mode(text);
        urp::ClosedLoopOptions check;
        check.mode = a.loop.mode;
        urp::validate(check);
      } catch (const urp::InputError& e) {
        flag_error(arg, e.what());
      }
    } else if (arg.rfind("-", 0) == 0) {
      flag_error(arg, "unknown flag (see relay_fly --help)");
    } else {
      flag_error("'" + arg + "'", "unexpected argument (see relay_fly --help)");
    }
  }
  if (a.config.empty()) flag_error("--config", "is required");
  if (a.plan.empty()) flag_error("--plan", "is required");
  // The loop triggers on what was given: the error, the shortfall, or both.
  if ((a.upset_at_s >= 0.0) != (a.upset_m != urp::Vec2::Zero()))
    flag_error(a.upset_at_s >= 0.0 ? "--upset-m" : "--upset-at-s", "an upset needs both --upset-at-s and a non-zero --upset-m");
  if (!shortfall_set) a.loop.shortfall_bits_per_hz = 0.0;
  if (shortfall_set && !a.closed_loop) {
    a.loop.tracking_error_m = 0.0;
    a.closed_loop = true;
  }
  return a;
}

std::string events_json(const std::vector<urp::ClosedLoopEvent>& events) {
  std::string j = "[";
  for (std::size_t i = 0; i < events.size(); ++i) {
    const urp::ClosedLoopEvent& e = events[i];
    j += std::string(i ? ",\n    " : "\n    ") + "{\"t_s\": " + urp::json_number(e.t_s) +
         ", \"reason\": " + urp::json_string(e.reason) + ", \"published\": " + (e.published ? "true" : "false") +
         ", \"segment_start_s\": " + urp::json_number(e.segment_start_s) + ", \"first_slot\": " +
         std::to_string(e.first_slot) + ", \"segment_secrecy_bits_per_hz\": " +
         urp::json_number(e.segment_secrecy_bits_per_hz) + ", \"keep_secrecy_bits_per_hz\": " +
         urp::json_number(e.keep_secrecy_bits_per_hz) + ", \"message\": " + urp::json_string(e.message) + "}";
  }
  return j + (events.empty() ? "]" : "\n  ]");
}

std::string flight_json(const Args& a, const urp::Scenario& s, const urp::FlightOptions& o, const urp::FlightResult& r,
                        const urp::ClosedLoopFlight* loop) {
  const double dt = s.slot_s;
  std::string j = "{\n";
  auto field = [&](const std::string& key, const std::string& value, bool last = false) {
    j += "  \"" + key + "\": " + value + (last ? "\n" : ",\n");
  };
  field("config", urp::json_string(a.config));
  field("plan", urp::json_string((fs::path(a.plan) / "plan.csv").string()));
  field("slots", std::to_string(s.slots()));
  field("slot_s", urp::json_number(dt));
  field("planned_secrecy_bits_per_hz", urp::json_number(r.planned_secrecy_bits_per_hz));
  field("realized_secrecy_bits_per_hz", urp::json_number(r.realized_secrecy_bits_per_hz));
  field("realized_ratio", urp::json_number(r.realized_ratio));
  field("realized_received_bits_per_hz", urp::json_number(r.realized.received_total * dt));
  field("realized_delivered_bits_per_hz", urp::json_number(r.realized.delivered_total * dt));
  field("realized_bob_shortfall_bits_per_hz", urp::json_number(r.realized.shortfall_total * dt));
  field("max_tracking_error_m", urp::json_number(r.max_tracking_error_m));
  field("mean_tracking_error_m", urp::json_number(r.mean_tracking_error_m));
  field("worst_commanded_accel_mps2", urp::json_number(r.worst_commanded_accel_mps2));
  field("worst_demanded_accel_mps2", urp::json_number(r.worst_demanded_accel_mps2));
  field("saturated_fraction", urp::json_number(r.saturated_fraction));
  field("accel_limit_mps2", urp::json_number(r.accel_limit_mps2));
  field("energy_used_j", urp::json_number(r.energy_used_j));
  field("planned_energy_j", urp::json_number(r.planned_energy_j));
  field("max_speed_mps", urp::json_number(s.max_speed_mps));
  field("wind_mps", "[" + urp::json_number(o.wind.mean_mps.x()) + ", " + urp::json_number(o.wind.mean_mps.y()) + "]");
  field("gust_mps", urp::json_number(o.wind.gust_mps));
  field("gust_tau_s", urp::json_number(o.wind.gust_tau_s));
  field("noise_m", urp::json_number(o.wind.position_noise_m));
  field("upset_at_s", o.upset_at_s >= 0.0 ? urp::json_number(o.upset_at_s) : "null");
  field("upset_m", "[" + urp::json_number(o.upset_m.x()) + ", " + urp::json_number(o.upset_m.y()) + "]");
  field("seed", std::to_string(o.wind.seed));
  field("bandwidth_radps", urp::json_number(o.tracking.bandwidth_radps));
  field("damping", urp::json_number(o.tracking.damping));
  field("drag_per_s", urp::json_number(o.tracking.drag_per_s));
  field("step_s", urp::json_number(r.step_s));
  field("duration_s", urp::json_number(r.samples.empty() ? 0.0 : r.samples.back().t_s));
  field("samples", std::to_string(r.samples.size()));
  field("closed_loop", loop ? "true" : "false", loop == nullptr);
  if (loop) {
    field("closed_loop_tracking_error_m", urp::json_number(a.loop.tracking_error_m));
    field("closed_loop_shortfall_bits_per_hz", urp::json_number(a.loop.shortfall_bits_per_hz));
    field("closed_loop_lead_s", urp::json_number(a.loop.lead_time_s));
    field("closed_loop_holdoff_s", urp::json_number(a.loop.holdoff_s));
    field("closed_loop_mode", urp::json_string(urp::to_string(a.loop.mode)));
    field("segments_flown", std::to_string(loop->segments_flown));
    field("replans", events_json(loop->events), true);
  }
  return j + "}\n";
}

// Each file whole or not at all: written beside its place, then renamed over it.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot rename to '" + path.string() + "': " + ec.message());
  }
}

int run(int argc, char** argv) {
  const Args args = parse_args(argc, argv);

  urp::Scenario scenario;
  urp::PlannerOptions planner_options;
  try {
    urp::load_scenario_file(args.config, scenario, planner_options, args.overrides);
  } catch (const urp::InputError& e) {
    // An error in an override names it (source "--set"); one in the file names the file.
    std::cerr << "relay_fly: error: " << (e.source().rfind("--set", 0) == 0 ? "" : "--config: ") << e.what() << "\n";
    return 2;
  }

  const fs::path plan_path = fs::path(args.plan) / "plan.csv";
  std::error_code ec;
  if (!fs::is_regular_file(plan_path, ec)) flag_error("--plan", "no plan.csv in '" + args.plan + "'");
  urp::Plan plan;
  try {
    plan = urp::read_plan_csv_file(plan_path.string(), scenario.slot_s);
  } catch (const urp::InputError& e) {
    flag_error("--plan", e.what());
  }
  if (plan.slots() != scenario.slots())
    flag_error("--plan", plan_path.string() + " has " + std::to_string(plan.slots()) + " slots, but --config plans N = " +
                             std::to_string(scenario.slots()));

  if (!args.out.empty() && fs::exists(args.out, ec) && !fs::is_directory(args.out, ec))
    flag_error("--out", "'" + args.out + "' exists and is not a directory");

  urp::FlightOptions options;
  options.wind = args.wind;
  options.upset_at_s = args.upset_at_s;
  options.upset_m = args.upset_m;
  urp::FlightResult result;
  std::optional<urp::ClosedLoopFlight> loop;
  try {
    if (args.closed_loop) {
      urp::ClosedLoopOptions lo = args.loop;
      lo.planner = planner_options;
      loop = urp::fly_closed_loop(scenario, plan, options, lo);
      result = loop->flight;
    } else {
      result = urp::fly(scenario, plan, options);
    }
  } catch (const urp::InputError& e) {
    flag_error("--plan", e.what());
  }

  if (!args.out.empty()) {
    fs::create_directories(args.out, ec);
    if (ec) flag_error("--out", "cannot create '" + args.out + "': " + ec.message());
    write_atomically(fs::path(args.out) / "flown.csv", urp::format_flown_csv(result.samples));
    write_atomically(fs::path(args.out) / "flight.json", flight_json(args, scenario, options, result, loop ? &*loop : nullptr));
  }

  char line[512];
  std::snprintf(line, sizeof(line),
                "planned %.6f bits/Hz, realized %.6f bits/Hz (ratio %.6f); tracking error max %.4f m, mean %.4f m; "
                "worst accel %.4f m/s^2 (limit %.4g, demand %.4g); energy %.0f J (planned %.0f J); wind (%g, %g) m/s, "
                "gust %g m/s, seed %u",
                result.planned_secrecy_bits_per_hz, result.realized_secrecy_bits_per_hz, result.realized_ratio,
                result.max_tracking_error_m, result.mean_tracking_error_m, result.worst_commanded_accel_mps2,
                result.accel_limit_mps2, result.worst_demanded_accel_mps2, result.energy_used_j,
                result.planned_energy_j, options.wind.mean_mps.x(),
                options.wind.mean_mps.y(), options.wind.gust_mps, static_cast<unsigned>(options.wind.seed));
  std::cout << line << "\n";
  if (loop) {
    int published = 0;
    for (const auto& e : loop->events) published += e.published ? 1 : 0;
    std::cout << "closed loop: " << loop->events.size() << " trigger(s), " << published << " segment(s) planned, "
              << loop->segments_flown << " flown\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "relay_fly: error: " << e.what() << "\n";
    return 3;
  } catch (...) {
    std::cerr << "relay_fly: error: unknown exception\n";
    return 3;
  }
}
