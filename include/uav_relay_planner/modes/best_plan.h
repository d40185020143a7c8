// The default mode "best": a portfolio that returns the best feasible plan among everything it
// evaluated. Every candidate is judged by evaluate() on the scenario itself, and the result is
// never below any of them:
// - the silent relay (its own trajectory with zero power: rate 0, always feasible);
// - the static relay and the data ferry, when both endpoints are free (else their plans do not
//   start/end where the scenario says);
// - continuation: AO (mode "ao", the paper's Algorithm 1) from the usual starting plans at a lower
//   effective SNR (every budget and ref_snr_db lowered by the same dB, which is the same problem in
//   budget units), its plan carried upward with the powers scaled so every rate stays equal
//   (feasible, same secrecy), then AO again at the next rung, up to the scenario's own SNR;
// - AO from the usual starting plans at the scenario's own SNR only on the fine mesh (above
//   kMeshSlots) or when the run stopped before any plan was made: at N <= 400 it never won on the
//   paper configs and cost a quarter of the time (issue 21);
// - the joint NLP (Ipopt on the full nonconvex problem) from the best plan so far (N <= 400;
//   not on a flat ladder rung, below);
// - the exact improvements on the final plan: the relay silenced wherever the strongest eve hears
//   it at least as well as Bob (the slot's secrecy term becomes 0 and both causality chains only
//   loosen), then a DC power re-solve at that trajectory with those slots kept silent.
// The ladder (issue 20): where the strongest link's peak SNR is kLadderFloorPeakSnrDb or more,
// the whole portfolio first runs at each whole kLadderStepDb below the scenario's ref_snr_db down
// to that floor, lowest first, and every rung above the lowest is also offered the rung below's
// best, carried up (and its AO polish, from the plan as carried and with the powers it had there);
// such a rung runs no continuation of its own. A rung computes exactly what plan_best() returns at
// its SNR, so the result never falls below the default's own at a whole number of steps lower in
// ref_snr_db, or in both budgets (the same problem in budget units, up to rounding).
// Above kMeshSlots slots the same portfolio runs on a coarse mesh of kCoarseSlots slots, its plan
// is interpolated onto the fine slots (feasibility restored by scaling the relay power) and
// polished there by AO; AO from the usual starts and the exact improvements run on the fine mesh.
// The members are one table (portfolio_members() in best_plan.cpp), run in order, all as parts of
// the one planning run (search/run_context.h). The result's status is the winner's own, or
// cancelled / time limit when any member was stopped; a member that reports kInfeasible is never kept.
#pragma once

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/model/scenario.h"
#include "uav_relay_planner/search/run_context.h"
#include "uav_relay_planner/solve_result.h"

namespace uav_relay_planner {

// Above this many slots the joint NLP stops converging in its iteration cap (issue 11: N = 800
// hit 1500 Ipopt iterations): the portfolio runs on a coarse mesh instead.
constexpr int kMeshSlots = 400;
// Slots of the coarse mesh (the joint NLP converges there in about a second).
constexpr int kCoarseSlots = 200;
// The ladder (issue 20): at a peak link SNR (the strongest link at the UAV's closest approach, the
// larger budget) of kLadderFloorPeakSnrDb or more, the whole portfolio runs at every kLadderStepDb
// of ref_snr_db from that floor up, each rung starting also from the rung below's best: the result
// is never below plan_best() at a whole number of steps lower in ref_snr_db (or in both budgets,
// the same problem in budget units). Below the floor one rung: there the rate rises steeply with
// the SNR (config/paper.yaml, 2 s slots, peak 20 dB: +36 % for +10 dB), above it it flattens
// (+0.6 % from 50 to 60 dB) and plans of a lower SNR could win.
constexpr double kLadderStepDb = 10.0;
constexpr double kLadderFloorPeakSnrDb = 30.0;
// A ladder rung whose best gains less than this over the rung below's is flat: no joint step there.
constexpr double kLadderFlatRelativeGain = 1e-4;
// Continuation rungs below the scenario's own SNR, and their spacing.
constexpr int kContinuationRungs = 2;
constexpr double kContinuationStepDb = 10.0;
// AO's relative tolerance at the rungs below the scenario (at least the caller's). At 1e-4 the
// 60 dB rung of config/paper.yaml ran 24 outer iterations, the last ten gaining 1.0 % in all.
// best's Ipopt iterations on paper.yaml: 1438 at 1e-4, 941 at 1e-2, 833 at 2e-2, all at the same
// rate; 5e-2 cost paper_obstacles.yaml 0.50 % of its rate, 2e-2 0.059 % (README, Benchmark).
constexpr double kRungRelativeTolerance = 2e-2;

// `initial`, if given, is one more AO starting plan. Validates the inputs (InputError).
SolveResult plan_best(const Scenario& scenario, const PlannerOptions& options, const ProgressCallback& progress = {},
                      const Plan* initial = nullptr);
// The same as a part of `run` (plan_relay(), replan()): every member stops when the run should.
SolveResult plan_best(const Scenario& scenario, const PlannerOptions& options, const RunContext& run,
                      const Plan* initial = nullptr);

// The plan with the relay silent in every slot where the strongest eavesdropper's channel gain
// from the UAV is at least Bob's. Never lowers the secrecy rate and keeps a feasible plan feasible.
Plan silence_overheard_relay(const Scenario& scenario, const Plan& plan);

// `coarse` (planned on `coarse_scenario`, same horizon) on the slots of `fine_scenario`: the same
// flown path, its slow moves compressed when the fine flight is shorter (both endpoints fixed:
// moves * slot_s is T + slot_s) so that every fine move stays within the fine V; each slot's
// powers from the coarse slot nearest along the flight, the budgets and the idle first relay /
// last source slot enforced. Causality may need a relay power scaling afterwards.
Plan interpolate_plan(const Scenario& coarse_scenario, const Plan& coarse, const Scenario& fine_scenario);

}  // namespace uav_relay_planner
