// A smooth NLP built from named pieces: variable blocks, constraint rows made of terms, and
// objective terms. Every term is a closed-form function of at most four variables with exact
// gradient and Hessian, so the Jacobian and Hessian sparsity follow from the terms alone and are
// computed once (see CompiledProblem).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace uav_relay_planner {
namespace nlp {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class TermKind {
  kLinear,      // a * v0
  kSlackRate,   // a * log2(1 + b / (c + v0))           rate with a squared-distance slack
  kPowerRate,   // a * log2(1 + b * v0)                 rate of a power variable
  kSqDist,      // a * ((v0 - b)^2 + (v1 - c)^2)         squared distance to a fixed point
  kSqDiff,      // a * ((v0 - v1)^2 + (v2 - v3)^2)       squared distance between two points
  kJointRate,   // a * log2(1 + b * v2 / (c + (v0 - d)^2 + (v1 - e)^2))  rate in position and power
  kDiskRate,    // a * log2(1 + b * v2 / (c + S(|(v0 - d, v1 - e)|)))  the same to the nearest point of
                // a disk of radius r: S = smoothed max(0, rho - r)^2 (disk_gap_sq)
  kInvSq,       // a / v0^2                              (v0 > 0; convex for a > 0: the energy slack)
  kDistCube,    // a * |(v0 - b, v1 - c)|^3              a move from a fixed point, cubed (convex, C2)
  kDiffCube,    // a * |(v0 - v1, v2 - v3)|^3            a move between two points, cubed (convex, C2)
};

// S(rho) = max(0, rho - r)^2 made C2 in the band r < rho < r + w: with t = rho - r,
// S = t^2 - t^2 (1 - t/w)^3 there, which is <= t^2, so a rate computed with S bounds the exact
// worst case from above (conservative), and is exact beyond r + w. Sets S' and S'' if non-null.
double disk_gap_sq(double rho, double r, double w, double* d1, double* d2);

struct Term {
  TermKind kind = TermKind::kLinear;
  std::array<int, 4> var{{-1, -1, -1, -1}};
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0, e = 0.0;
  double r = 0.0, w = 0.0;  // kDiskRate: disk radius and smoothing width
  int arity() const;
  // Value; gradient (arity entries) and dense Hessian (arity x arity, row-major) if non-null.
  double eval(const double* x, double* grad, double* hess) const;
};

Term linear(int v, double a);
Term slack_rate(int v, double a, double b, double c);
Term power_rate(int v, double a, double b);
Term sq_dist(int vx, int vy, double a, double px, double py);
Term sq_diff(int x0, int x1, int y0, int y1, double a);
Term joint_rate(int vx, int vy, int vp, double a, double b, double c, double px, double py);
Term disk_rate(int vx, int vy, int vp, double a, double b, double c, double px, double py, double r, double w);
Term inv_sq(int v, double a);
Term dist_cube(int vx, int vy, double a, double px, double py);
Term diff_cube(int x0, int x1, int y0, int y1, double a);

// lower <= sum(terms) <= upper; constants belong in the bounds.
struct Row {
  std::vector<Term> terms;
  double lower = -kInf;
  double upper = kInf;
};

struct Block {
  std::string name;
  int offset = 0;
  int count = 0;
};

class Problem {
 public:
  // Adds `count` variables with common bounds and start value; returns the first index.
  int add_variables(const std::string& name, int count, double lower, double upper, double start);
  void set_variable(int index, double lower, double upper, double start);
  // Rows are grouped in named blocks for diagnostics.
  void begin_constraints(const std::string& name);
  int add_row(Row row);
  void add_objective(const Term& term) { objective_.push_back(term); }  // maximised

  int num_variables() const { return static_cast<int>(start_.size()); }
  int num_rows() const { return static_cast<int>(rows_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  const std::vector<double>& start() const { return start_; }
  std::vector<double>& start() { return start_; }
  const std::vector<Row>& rows() const { return rows_; }
  const std::vector<Term>& objective() const { return objective_; }
  const std::vector<Block>& variable_blocks() const { return variable_blocks_; }
  const std::vector<Block>& constraint_blocks() const { return constraint_blocks_; }

  double objective_value(const std::vector<double>& x) const;
  std::vector<double> row_values(const std::vector<double>& x) const;
  // Largest violation of any row or variable bound at x.
  double max_violation(const std::vector<double>& x) const;

 private:
  std::vector<double> lower_, upper_, start_;
  std::vector<Row> rows_;
  std::vector<Term> objective_;
  std::vector<Block> variable_blocks_, constraint_blocks_;
};

// Sparsity and scatter maps computed once; evaluation is then allocation-free.
class CompiledProblem {
 public:
  explicit CompiledProblem(const Problem& problem);
  const Problem& problem() const { return problem_; }
  int jacobian_nonzeros() const { return static_cast<int>(jac_row_.size()); }
  int hessian_nonzeros() const { return static_cast<int>(hess_row_.size()); }
  const std::vector<int>& jacobian_rows() const { return jac_row_; }
  const std::vector<int>& jacobian_cols() const { return jac_col_; }
  const std::vector<int>& hessian_rows() const { return hess_row_; }  // lower triangle
  const std::vector<int>& hessian_cols() const { return hess_col_; }

  double objective(const double* x) const;  // maximised quantity
  void objective_gradient(const double* x, double* grad) const;
  void constraints(const double* x, double* g) const;
  void jacobian(const double* x, double* values) const;
  // Hessian of objective_factor * objective + sum lambda_i * row_i, lower triangle values.
  // With `convex_signs`, a multiplier of the wrong sign for its row (negative on an upper bound,
  // positive on a lower bound) counts as 0: for a convex problem the Hessian then stays PSD, as
  // it is at any KKT point, where it is exact. Interior-point iterates can carry such multipliers
  // and would otherwise force large inertia corrections.
  void hessian(const double* x, double objective_factor, const double* lambda, double* values,
               bool convex_signs = false) const;

 private:
  struct Placed {
    const Term* term;
    int row;                   // -1 for the objective
    std::array<int, 4> jac{};  // positions in the Jacobian values
    std::array<int, 10> hess{};  // positions of the lower-triangle pairs (i >= j), -1 if absent
  };
  const Problem& problem_;
  std::vector<Placed> placed_;
  std::vector<int> jac_row_, jac_col_, hess_row_, hess_col_;
};

}  // namespace nlp
}  // namespace uav_relay_planner
