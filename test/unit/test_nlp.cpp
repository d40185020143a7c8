// Every subproblem's exact derivatives against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/derivative_check.h"
#include "uav_relay_planner/search/repair.h"
#include "uav_relay_planner/starts/initial_plan.h"
#include "uav_relay_planner/nlp/ipopt_solver.h"
#include "uav_relay_planner/problems/power_problem.h"
#include "uav_relay_planner/problems/trajectory_problem.h"

namespace uav_relay_planner {
namespace {

// A small paper-like scenario with two eavesdroppers, so the max-over-Eves epigraph is built too.
Scenario small_scenario() {
  Scenario s;
  s.slot_s = 10.0;  // N = 10
  s.eves.push_back(Vec3(1500, -300, 0));
  return s;
}

std::vector<double> perturbed_start(const nlp::Problem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.02, 0.08);
  std::vector<double> x = p.start();
  for (double& v : x) v += jitter(rng);  // stay inside the domain (slacks, powers >= 0)
  return x;
}

using uav_relay_planner_test::check_derivatives;

TEST(NlpDerivatives, TrajectorySubproblemMatchesFiniteDifferences) {
  const Scenario s = small_scenario();
  const Plan plan = initial_plan(s);
  const TrajectoryProblem problem(s, plan);
  check_derivatives(problem.problem(), perturbed_start(problem.problem(), 1));
}

TEST(NlpDerivatives, PowerSubproblemMatchesFiniteDifferences) {
  const Scenario s = small_scenario();
  const Plan plan = initial_plan(s);
  const PowerProblem problem(s, plan);
  check_derivatives(problem.problem(), perturbed_start(problem.problem(), 2));
}

TEST(NlpDerivatives, JointRateTermMatchesFiniteDifferences) {
  nlp::Problem p;
  p.add_variables("q", 2, -nlp::kInf, nlp::kInf, 0.3);
  p.add_variables("power", 1, 0.0, nlp::kInf, 0.8);
  p.add_variables("other", 1, -nlp::kInf, nlp::kInf, 0.1);
  p.add_objective(nlp::joint_rate(0, 1, 2, 1.0, 2.0, 0.01, 0.5, -0.2));
  nlp::Row row;
  row.terms.push_back(nlp::joint_rate(0, 1, 2, -0.5, 3.0, 0.04, 1.0, 0.1));
  row.terms.push_back(nlp::sq_diff(0, 3, 1, 2, 0.7));
  row.upper = 1.0;
  p.add_row(row);
  check_derivatives(p, {0.31, -0.12, 0.9, 0.45});
}

TEST(NlpDerivatives, DiskRateTermMatchesFiniteDifferences) {
  // Disk of radius 0.1 km around (0.5, -0.2), smoothed over 0.02 km: points far out, in the band
  // and over the disk.
  for (const std::vector<double>& at : {std::vector<double>{0.9, 0.3, 0.8, 0.1}, {0.61, -0.2, 0.8, 0.1},
                                        {0.5, -0.087, 0.8, 0.1}, {0.52, -0.18, 0.8, 0.1}}) {
    nlp::Problem p;
    p.add_variables("q", 2, -nlp::kInf, nlp::kInf, 0.3);
    p.add_variables("power", 1, 0.0, nlp::kInf, 0.8);
    p.add_variables("other", 1, -nlp::kInf, nlp::kInf, 0.1);
    p.add_objective(nlp::disk_rate(0, 1, 2, 1.0, 2.0, 0.01, 0.5, -0.2, 0.1, 0.02));
    nlp::Row row;
    row.terms.push_back(nlp::disk_rate(0, 1, 2, -0.5, 3.0, 0.04, 0.5, -0.2, 0.1, 0.02));
    row.terms.push_back(nlp::sq_diff(0, 3, 1, 2, 0.7));
    row.upper = 1.0;
    p.add_row(row);
    check_derivatives(p, at);
  }
}

TEST(NlpDerivatives, TheSmoothedDiskGapNeverExceedsTheExactOneAndIsExactBeyondItsBand) {
  const double r = 0.1, w = 0.02;
  for (double rho = 0.0; rho < 0.3; rho += 0.0007) {
    const double exact = std::pow(std::max(0.0, rho - r), 2);
    const double smooth = nlp::disk_gap_sq(rho, r, w, nullptr, nullptr);
    ASSERT_LE(smooth, exact + 1e-15) << "rho = " << rho;
    if (rho >= r + w) ASSERT_EQ(smooth, exact) << "rho = " << rho;
  }
}

TEST(NlpSparsity, CausalityKeepsTheJacobianLinearInN) {
  auto nonzeros_per_slot = [](double slot_s) {
    Scenario s;
    s.slot_s = slot_s;
    const Plan plan = initial_plan(s);
    const TrajectoryProblem problem(s, plan);
    const nlp::CompiledProblem c(problem.problem());
    return double(c.jacobian_nonzeros()) / s.slots();
  };
  const double small = nonzeros_per_slot(1.0), large = nonzeros_per_slot(0.1);  // N = 100 and 1000
  EXPECT_NEAR(large, small, 0.05 * small) << "Jacobian nonzeros per slot should not grow with N";
}

}  // namespace
}  // namespace uav_relay_planner

namespace uav_relay_planner {
namespace {

// Our sparse LDL^T (served to Ipopt as its ma27) and Debian's MUMPS solve the same subproblems to
// the same optimum: the trajectory step of the paper scenario (with a no-fly zone, so the keep-out
// rows are in it) and the power step.
TEST(LinearSolver, SparseLdlAndMumpsReachTheSameOptimum) {
  Scenario s;
  s.slot_s = 2.0;  // N = 50
  s.no_fly_zones = {NoFlyZone::cylinder(Vec2(1000, -300), 80.0)};
  const Plan start = initial_plan(s);
  Plan feasible = start;
  scale_relay_power_to_feasible(s, feasible);
  const TrajectoryProblem trajectory(s, start);
  const PowerProblem power(s, feasible);
  for (const nlp::Problem* problem : {&trajectory.problem(), &power.problem()}) {
    nlp::IpoptOptions ldl, mumps;
    mumps.linear_solver = "mumps";
    const nlp::NlpResult a = nlp::solve(*problem, ldl);
    const nlp::NlpResult b = nlp::solve(*problem, mumps);
    ASSERT_TRUE(a.usable()) << "ldl: " << nlp::to_string(a.status);
    ASSERT_TRUE(b.usable()) << "mumps: " << nlp::to_string(b.status);
    EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, std::abs(b.objective)))
        << "ldl " << a.iterations << " its, mumps " << b.iterations << " its";
    EXPECT_LE(problem->max_violation(a.solution.x), 1e-6);
  }
}

}  // namespace
}  // namespace uav_relay_planner
