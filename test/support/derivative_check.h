// Derivative checks shared by the core tests: an nlp::Problem's gradient, Jacobian and Lagrangian
// Hessian against central differences (gtest assertions).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner_test {

// Compares gradient, Jacobian and Lagrangian Hessian with central differences at x.
inline void check_derivatives(const uav_relay_planner::nlp::Problem& problem, const std::vector<double>& x) {
  const uav_relay_planner::nlp::CompiledProblem c(problem);
  const int n = problem.num_variables(), m = problem.num_rows();
  const double h = 1e-6;
  std::vector<double> grad(n), jac(c.jacobian_nonzeros()), g_plus(m), g_minus(m);
  c.objective_gradient(x.data(), grad.data());
  c.jacobian(x.data(), jac.data());
  std::vector<double> dense_jac(static_cast<size_t>(m) * n, 0.0);
  for (int k = 0; k < c.jacobian_nonzeros(); ++k)
    dense_jac[static_cast<size_t>(c.jacobian_rows()[k]) * n + c.jacobian_cols()[k]] += jac[k];

  // Lagrangian with arbitrary weights, as Ipopt uses it.
  std::vector<double> lambda(m);
  for (int r = 0; r < m; ++r) lambda[r] = 0.3 + 0.1 * (r % 7);
  const double sigma = 0.7;
  auto lagrangian_gradient = [&](const std::vector<double>& at) {
    std::vector<double> lg(n), jv(c.jacobian_nonzeros());
    c.objective_gradient(at.data(), lg.data());
    for (double& v : lg) v *= sigma;
    c.jacobian(at.data(), jv.data());
    for (int k = 0; k < c.jacobian_nonzeros(); ++k) lg[c.jacobian_cols()[k]] += lambda[c.jacobian_rows()[k]] * jv[k];
    return lg;
  };
  std::vector<double> hess(c.hessian_nonzeros());
  c.hessian(x.data(), sigma, lambda.data(), hess.data());
  std::vector<double> dense_hess(static_cast<size_t>(n) * n, 0.0);
  for (int k = 0; k < c.hessian_nonzeros(); ++k) {
    dense_hess[static_cast<size_t>(c.hessian_rows()[k]) * n + c.hessian_cols()[k]] += hess[k];
    if (c.hessian_rows()[k] != c.hessian_cols()[k])
      dense_hess[static_cast<size_t>(c.hessian_cols()[k]) * n + c.hessian_rows()[k]] += hess[k];
  }

  for (int i = 0; i < n; ++i) {
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (c.objective(xp.data()) - c.objective(xm.data())) / (2 * h);
    ASSERT_NEAR(grad[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "objective gradient, variable " << i;
    c.constraints(xp.data(), g_plus.data());
    c.constraints(xm.data(), g_minus.data());
    for (int r = 0; r < m; ++r) {
      const double fdj = (g_plus[r] - g_minus[r]) / (2 * h);
      ASSERT_NEAR(dense_jac[static_cast<size_t>(r) * n + i], fdj, 1e-5 * std::max(1.0, std::abs(fdj)))
          << "Jacobian row " << r << " variable " << i;
    }
    const std::vector<double> lp = lagrangian_gradient(xp), lm = lagrangian_gradient(xm);
    for (int j = 0; j < n; ++j) {
      const double fdh = (lp[j] - lm[j]) / (2 * h);
      ASSERT_NEAR(dense_hess[static_cast<size_t>(j) * n + i], fdh, 1e-4 * std::max(1.0, std::abs(fdh)))
          << "Hessian (" << j << ", " << i << ")";
    }
  }
}

// The first row of the named constraint block, or -1 when the problem has no such rows.
inline int block_row(const uav_relay_planner::nlp::Problem& p, const std::string& name) {
  for (const uav_relay_planner::nlp::Block& b : p.constraint_blocks())
    if (b.name == name && b.count > 0) return b.offset;
  return -1;
}

}  // namespace uav_relay_planner_test
