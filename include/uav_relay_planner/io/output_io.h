// Writing a solve's results: plan.csv, history.csv, summary.json (and iterates.csv).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Thrown when an output file or directory cannot be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// JSON values as the output files write them: a number at full precision (%.17g), null when not
// finite; a string quoted with ", \ and control characters escaped.
std::string json_number(double v);
std::string json_string(const std::string& s);

// plan.csv: one row per slot,
//   n,t_s,x_m,y_m,z_m,source_power_w,relay_power_w,rate_relay,rate_bob,rate_eve,propulsion_power_w
// n counts from 1 (the paper's slot index); t_s is the slot's midpoint (n - 0.5) * slot_s;
// z_m is the fixed altitude; rates are the evaluator's per-slot values in bits/s/Hz (rate_eve is
// the strongest eavesdropper's); propulsion_power_w is Evaluation::move_power_w of the move into
// the slot's point (empty for slot 1 with a free start). Numbers are written with full precision (%.17g).
std::string format_plan_csv(const Scenario& scenario, const SolveResult& result);

// history.csv: one row per iterate,
//   outer,inner,stage,secrecy_rate_bits_per_hz,avg_secrecy_rate_bps_hz,max_violation,feasible,
//   ipopt_iterations,elapsed_s
// feasible is 1 or 0.
std::string format_history_csv(const SolveResult& result);

// iterates.csv (only when SolveResult.iterate_plans is non-empty, i.e. keep_iterate_plans): one row
// per slot of every kept iterate,
//   iterate,outer,inner,stage,n,x_m,y_m,source_power_w,relay_power_w
std::string format_iterates_csv(const Scenario& scenario, const SolveResult& result);

// True when the result holds a plan of the scenario's N slots, whose flight reference
// (flight/reference.h) reference.csv and summary.json's reference_* fields describe.
bool has_reference(const Scenario& scenario, const SolveResult& result);
// reference.csv: the plan's flight reference at vehicle.setpoint_rate_hz (format_reference_csv of
// flight/reference.h).
std::string format_reference_csv(const Scenario& scenario, const SolveResult& result);

// summary.json: a flat JSON object (plus a "violations" object) with the result, the status and
// the scenario size. Non-finite numbers are written as null; secrecy_bits is null without a
// bandwidth; initial_* are null without history. With any eve uncertainty it also holds
// avg_guaranteed_secrecy_rate_bps_hz, guaranteed_secrecy_rate_bits_per_hz and eve_uncertainty_m.
// `extra` adds fields at the end: key and JSON value text (e.g. a resumed mission's resumed_at_slot).
using JsonFields = std::vector<std::pair<std::string, std::string>>;
std::string format_summary_json(const Scenario& scenario, const SolveResult& result, const std::string& mode_name,
                                const JsonFields& extra = {});

// Writes DIR/plan.csv, DIR/history.csv, DIR/summary.json, DIR/reference.csv (when the result holds
// a plan; has_reference()) (and DIR/iterates.csv when the result kept iterate plans), creating DIR if missing. The set is written into a new sibling directory
// and swapped with DIR in one renameat2(RENAME_EXCHANGE), so a reader sees the old set or the new
// one, never a mix, and files of an earlier run that this one does not write are gone with the
// old set. A failure leaves DIR as it was. DIR may hold only files of these names (it is replaced
// whole): anything else is refused, and so is the current directory or one holding it. An existing
// DIR keeps its mode (setgid and sticky bits too), owner and group: the new directory is given
// them before the swap; when it cannot be (another owner and we are not root, or DIR carries
// extended attributes such as ACLs) the files are renamed into DIR one by one instead (each file
// whole, the set not atomic). Throws OutputError.
// `scenario_yaml` (to_yaml() of what was planned, io/scenario_schema.h), when given, is written as
// DIR/scenario.yaml: `relay_plan --config DIR/scenario.yaml` plans the same scenario again.
void write_outputs(const std::string& dir, const Scenario& scenario, const SolveResult& result,
                   const std::string& mode_name, const JsonFields& extra_summary = {},
                   const std::string& scenario_yaml = {});

// The checks write_outputs() makes before writing (DIR is absent, or a directory holding only
// output files; not the current directory; not a dangling symlink), and a real write probe (a
// staging directory made and removed beside DIR, or the nearest existing ancestor writable), for
// callers that want to refuse a bad DIR before a long solve. Throws OutputError.
void check_output_directory(const std::string& dir);

}  // namespace uav_relay_planner
