#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "uav_relay_planner/nlp/problem.h"

namespace uav_relay_planner {
namespace nlp {

namespace {

const double kInvLn2 = 1.0 / std::log(2.0);

// Index of the lower-triangle pair (i >= j) of a local Hessian.
int pair_index(int i, int j) { return i * (i + 1) / 2 + j; }

// a |d|^3 for d = (dx, dy): gradient 3 a |d| d, Hessian 3 a (|d| I + d d^T / |d|), which tends to
// 0 at d = 0 (so the term is C2 there too). Returns the value; g[2] and h[3] = (xx, xy, yy).
double norm_cube(double a, double dx, double dy, double* g, double* h) {
  const double r = std::sqrt(dx * dx + dy * dy);
  if (g) { g[0] = 3 * a * r * dx; g[1] = 3 * a * r * dy; }
  if (h) {
    const double k = r > 0.0 ? 3 * a / r : 0.0;
    h[0] = 3 * a * r + k * dx * dx;
    h[1] = k * dx * dy;
    h[2] = 3 * a * r + k * dy * dy;
  }
  return a * r * r * r;
}

}  // namespace

int Term::arity() const {
  switch (kind) {
    case TermKind::kLinear:
    case TermKind::kSlackRate:
    case TermKind::kPowerRate:
    case TermKind::kInvSq: return 1;
    case TermKind::kSqDist:
    case TermKind::kDistCube: return 2;
    case TermKind::kJointRate:
    case TermKind::kDiskRate: return 3;
    case TermKind::kSqDiff:
    case TermKind::kDiffCube: return 4;
  }
  return 0;
}

double Term::eval(const double* x, double* grad, double* hess) const {
  const int k = arity();
  if (hess) std::fill(hess, hess + k * k, 0.0);
  switch (kind) {
    case TermKind::kLinear:
      if (grad) grad[0] = a;
      return a * x[0];
    case TermKind::kSlackRate: {
      const double low = c + x[0], high = c + x[0] + b;
      if (grad) grad[0] = a * kInvLn2 * (1.0 / high - 1.0 / low);
      if (hess) hess[0] = a * kInvLn2 * (1.0 / (low * low) - 1.0 / (high * high));
      return a * kInvLn2 * std::log1p(b / low);  // log1p keeps tiny rates
    }
    case TermKind::kPowerRate: {
      const double u = 1.0 + b * x[0];
      if (grad) grad[0] = a * kInvLn2 * b / u;
      if (hess) hess[0] = -a * kInvLn2 * b * b / (u * u);
      return a * kInvLn2 * std::log1p(b * x[0]);
    }
    case TermKind::kSqDist: {
      const double dx = x[0] - b, dy = x[1] - c;
      if (grad) { grad[0] = 2 * a * dx; grad[1] = 2 * a * dy; }
      if (hess) { hess[0] = 2 * a; hess[3] = 2 * a; }
      return a * (dx * dx + dy * dy);
    }
    case TermKind::kSqDiff: {
      const double dx = x[0] - x[1], dy = x[2] - x[3];
      if (grad) { grad[0] = 2 * a * dx; grad[1] = -2 * a * dx; grad[2] = 2 * a * dy; grad[3] = -2 * a * dy; }
      if (hess) {
        hess[0 * 4 + 0] = hess[1 * 4 + 1] = hess[2 * 4 + 2] = hess[3 * 4 + 3] = 2 * a;
        hess[0 * 4 + 1] = hess[1 * 4 + 0] = hess[2 * 4 + 3] = hess[3 * 4 + 2] = -2 * a;
      }
      return a * (dx * dx + dy * dy);
    }
    case TermKind::kJointRate: {
      const double dx = x[0] - d, dy = x[1] - e, p = x[2];
      const double den = c + dx * dx + dy * dy, u = den + b * p;
      const double s = a * kInvLn2;
      const double diff1 = 1.0 / u - 1.0 / den;                      // d/dr of log(u/den)
      const double diff2 = 1.0 / (den * den) - 1.0 / (u * u);        // -d2/dr2
      if (grad) { grad[0] = s * 2 * dx * diff1; grad[1] = s * 2 * dy * diff1; grad[2] = s * b / u; }
      if (hess) {
        hess[0] = s * (2 * diff1 + 4 * dx * dx * diff2);
        hess[4] = s * (2 * diff1 + 4 * dy * dy * diff2);
        hess[1] = hess[3] = s * 4 * dx * dy * diff2;
        hess[2] = hess[6] = s * (-2 * dx * b / (u * u));
        hess[5] = hess[7] = s * (-2 * dy * b / (u * u));
        hess[8] = -s * b * b / (u * u);
      }
      return s * std::log1p(b * p / den);
    }
    case TermKind::kDiskRate: {
      // Chain rule through S(rho): grad S = S' n, hess S = S'' n n^T + (S'/rho)(I - n n^T).
      const double dx = x[0] - d, dy = x[1] - e, p = x[2];
      const double rho = std::sqrt(dx * dx + dy * dy);
      double s1 = 0.0, s2 = 0.0;
      const double gap = disk_gap_sq(rho, r, w, &s1, &s2);
      const double den = c + gap, u = den + b * p;
      const double s = a * kInvLn2;
      const double diff1 = 1.0 / u - 1.0 / den, diff2 = 1.0 / (den * den) - 1.0 / (u * u);
      if (grad) { grad[0] = grad[1] = 0.0; grad[2] = s * b / u; }
      if (hess) hess[8] = -s * b * b / (u * u);
      if (s1 > 0.0) {  // outside the disk (rho > r > 0): S depends on the position
        const double nx = dx / rho, ny = dy / rho;
        const double gx = s1 * nx, gy = s1 * ny, tangential = s1 / rho;
        if (grad) { grad[0] = s * diff1 * gx; grad[1] = s * diff1 * gy; }
        if (hess) {
          const double hxx = s2 * nx * nx + tangential * (1.0 - nx * nx);
          const double hyy = s2 * ny * ny + tangential * (1.0 - ny * ny);
          const double hxy = (s2 - tangential) * nx * ny;
          hess[0] = s * (diff2 * gx * gx + diff1 * hxx);
          hess[4] = s * (diff2 * gy * gy + diff1 * hyy);
          hess[1] = hess[3] = s * (diff2 * gx * gy + diff1 * hxy);
          hess[2] = hess[6] = -s * b / (u * u) * gx;
          hess[5] = hess[7] = -s * b / (u * u) * gy;
        }
      }
      return s * std::log(u / den);
    }
    case TermKind::kInvSq: {
      const double v = x[0];
      if (grad) grad[0] = -2 * a / (v * v * v);
      if (hess) hess[0] = 6 * a / (v * v * v * v);
      return a / (v * v);
    }
    case TermKind::kDistCube: {
      double g[2], h[3];
      const double value = norm_cube(a, x[0] - b, x[1] - c, grad ? g : nullptr, hess ? h : nullptr);
      if (grad) { grad[0] = g[0]; grad[1] = g[1]; }
      if (hess) { hess[0] = h[0]; hess[1] = hess[2] = h[1]; hess[3] = h[2]; }
      return value;
    }
    case TermKind::kDiffCube: {
      // d = (x0 - x1, x2 - x3): variable i enters axis i / 2 with sign +1 (even i) or -1 (odd i).
      double g[2], h[3];
      const double value = norm_cube(a, x[0] - x[1], x[2] - x[3], grad ? g : nullptr, hess ? h : nullptr);
      if (grad) { grad[0] = g[0]; grad[1] = -g[0]; grad[2] = g[1]; grad[3] = -g[1]; }
      if (hess) {
        const double hd[2][2] = {{h[0], h[1]}, {h[1], h[2]}};
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) hess[i * 4 + j] = ((i % 2) == (j % 2) ? 1.0 : -1.0) * hd[i / 2][j / 2];
      }
      return value;
    }
  }
  return 0.0;
}

double disk_gap_sq(double rho, double r, double w, double* d1, double* d2) {
  const double t = rho - r;
  double value = 0.0, first = 0.0, second = 0.0;
  if (t >= w) {
    value = t * t, first = 2.0 * t, second = 2.0;
  } else if (t > 0.0) {
    const double x = t / w, m = 1.0 - x;
    // p(t) = t^2 (1 - t/w)^3 and its derivatives; S = t^2 - p.
    const double p = t * t * m * m * m;
    const double p1 = 2.0 * t * m * m * m - 3.0 * x * t * m * m;
    const double p2 = 2.0 * m * m * m - 12.0 * x * m * m + 6.0 * x * x * m;
    value = t * t - p, first = 2.0 * t - p1, second = 2.0 - p2;
  }
  if (d1) *d1 = first;
  if (d2) *d2 = second;
  return value;
}

Term linear(int v, double a) { Term t; t.kind = TermKind::kLinear; t.var[0] = v; t.a = a; return t; }
Term slack_rate(int v, double a, double b, double c) {
  Term t; t.kind = TermKind::kSlackRate; t.var[0] = v; t.a = a; t.b = b; t.c = c; return t;
}
Term power_rate(int v, double a, double b) {
  Term t; t.kind = TermKind::kPowerRate; t.var[0] = v; t.a = a; t.b = b; return t;
}
Term sq_dist(int vx, int vy, double a, double px, double py) {
  Term t; t.kind = TermKind::kSqDist; t.var = {vx, vy, -1, -1}; t.a = a; t.b = px; t.c = py; return t;
}
Term sq_diff(int x0, int x1, int y0, int y1, double a) {
  Term t; t.kind = TermKind::kSqDiff; t.var = {x0, x1, y0, y1}; t.a = a; return t;
}
Term disk_rate(int vx, int vy, int vp, double a, double b, double c, double px, double py, double r, double w) {
  Term t = joint_rate(vx, vy, vp, a, b, c, px, py);
  t.kind = TermKind::kDiskRate;
  t.r = r;
  t.w = w;
  return t;
}
Term joint_rate(int vx, int vy, int vp, double a, double b, double c, double px, double py) {
  Term t; t.kind = TermKind::kJointRate; t.var = {vx, vy, vp, -1};
  t.a = a; t.b = b; t.c = c; t.d = px; t.e = py;
  return t;
}

Term inv_sq(int v, double a) { Term t; t.kind = TermKind::kInvSq; t.var[0] = v; t.a = a; return t; }
Term dist_cube(int vx, int vy, double a, double px, double py) {
  Term t; t.kind = TermKind::kDistCube; t.var = {vx, vy, -1, -1}; t.a = a; t.b = px; t.c = py; return t;
}
Term diff_cube(int x0, int x1, int y0, int y1, double a) {
  Term t; t.kind = TermKind::kDiffCube; t.var = {x0, x1, y0, y1}; t.a = a; return t;
}

int Problem::add_variables(const std::string& name, int count, double lower, double upper, double start) {
  const int offset = num_variables();
  variable_blocks_.push_back({name, offset, count});
  lower_.insert(lower_.end(), count, lower);
  upper_.insert(upper_.end(), count, upper);
  start_.insert(start_.end(), count, start);
  return offset;
}

void Problem::set_variable(int index, double lower, double upper, double start) {
  lower_.at(index) = lower;
  upper_.at(index) = upper;
  start_.at(index) = start;
}

void Problem::begin_constraints(const std::string& name) {
  constraint_blocks_.push_back({name, num_rows(), 0});
}

int Problem::add_row(Row row) {
  if (constraint_blocks_.empty()) begin_constraints("constraints");
  for (const Term& t : row.terms)
    for (int i = 0; i < t.arity(); ++i)
      if (t.var[i] < 0 || t.var[i] >= num_variables()) throw std::logic_error("nlp: term uses unknown variable");
  rows_.push_back(std::move(row));
  ++constraint_blocks_.back().count;
  return num_rows() - 1;
}

namespace {
double term_value(const Term& t, const std::vector<double>& x) {
  double local[4];
  for (int i = 0; i < t.arity(); ++i) local[i] = x[t.var[i]];
  return t.eval(local, nullptr, nullptr);
}
}  // namespace

double Problem::objective_value(const std::vector<double>& x) const {
  double f = 0.0;
  for (const Term& t : objective_) f += term_value(t, x);
  return f;
}

std::vector<double> Problem::row_values(const std::vector<double>& x) const {
  std::vector<double> g(rows_.size(), 0.0);
  for (size_t r = 0; r < rows_.size(); ++r)
    for (const Term& t : rows_[r].terms) g[r] += term_value(t, x);
  return g;
}

double Problem::max_violation(const std::vector<double>& x) const {
  double worst = 0.0;
  const std::vector<double> g = row_values(x);
  for (size_t r = 0; r < rows_.size(); ++r)
    worst = std::max({worst, rows_[r].lower - g[r], g[r] - rows_[r].upper});
  for (size_t i = 0; i < x.size(); ++i) worst = std::max({worst, lower_[i] - x[i], x[i] - upper_[i]});
  return worst;
}

CompiledProblem::CompiledProblem(const Problem& problem) : problem_(problem) {
  std::unordered_map<long long, int> hess_pos;
  const long long n = problem.num_variables();
  auto hess_slot = [&](int i, int j) {
    if (i < j) std::swap(i, j);
    const long long key = i * n + j;
    auto it = hess_pos.find(key);
    if (it != hess_pos.end()) return it->second;
    const int pos = static_cast<int>(hess_row_.size());
    hess_pos.emplace(key, pos);
    hess_row_.push_back(i);
    hess_col_.push_back(j);
    return pos;
  };
  auto place = [&](const Term& t, int row, std::map<int, int>* row_cols) {
    Placed p{&t, row, {}, {}};
    p.hess.fill(-1);
    const int k = t.arity();
    for (int i = 0; i < k; ++i) {
      if (row_cols) {
        auto it = row_cols->find(t.var[i]);
        if (it == row_cols->end()) {
          it = row_cols->emplace(t.var[i], static_cast<int>(jac_row_.size())).first;
          jac_row_.push_back(row);
          jac_col_.push_back(t.var[i]);
        }
        p.jac[i] = it->second;
      }
      if (t.kind == TermKind::kLinear) continue;  // no curvature
      for (int j = 0; j <= i; ++j) {
        if (i != j && t.var[i] == t.var[j]) throw std::logic_error("nlp: a term repeats a variable");
        p.hess[pair_index(i, j)] = hess_slot(t.var[i], t.var[j]);
      }
    }
    placed_.push_back(p);
  };
  for (const Term& t : problem.objective()) place(t, -1, nullptr);
  for (int r = 0; r < problem.num_rows(); ++r) {
    std::map<int, int> row_cols;
    for (const Term& t : problem.rows()[r].terms) place(t, r, &row_cols);
  }
}

double CompiledProblem::objective(const double* x) const {
  double f = 0.0, local[4];
  for (const Placed& p : placed_) {
    if (p.row >= 0) break;  // objective terms come first
    for (int i = 0; i < p.term->arity(); ++i) local[i] = x[p.term->var[i]];
    f += p.term->eval(local, nullptr, nullptr);
  }
  return f;
}

void CompiledProblem::objective_gradient(const double* x, double* grad) const {
  std::fill(grad, grad + problem_.num_variables(), 0.0);
  double local[4], g[4];
  for (const Placed& p : placed_) {
    if (p.row >= 0) break;
    const int k = p.term->arity();
    for (int i = 0; i < k; ++i) local[i] = x[p.term->var[i]];
    p.term->eval(local, g, nullptr);
    for (int i = 0; i < k; ++i) grad[p.term->var[i]] += g[i];
  }
}

void CompiledProblem::constraints(const double* x, double* values) const {
  std::fill(values, values + problem_.num_rows(), 0.0);
  double local[4];
  for (const Placed& p : placed_) {
    if (p.row < 0) continue;
    for (int i = 0; i < p.term->arity(); ++i) local[i] = x[p.term->var[i]];
    values[p.row] += p.term->eval(local, nullptr, nullptr);
  }
}

void CompiledProblem::jacobian(const double* x, double* values) const {
  std::fill(values, values + jacobian_nonzeros(), 0.0);
  double local[4], g[4];
  for (const Placed& p : placed_) {
    if (p.row < 0) continue;
    const int k = p.term->arity();
    for (int i = 0; i < k; ++i) local[i] = x[p.term->var[i]];
    p.term->eval(local, g, nullptr);
    for (int i = 0; i < k; ++i) values[p.jac[i]] += g[i];
  }
}

void CompiledProblem::hessian(const double* x, double objective_factor, const double* lambda,
                              double* values, bool convex_signs) const {
  std::fill(values, values + hessian_nonzeros(), 0.0);
  double local[4], h[16];
  for (const Placed& p : placed_) {
    if (p.term->kind == TermKind::kLinear) continue;
    double weight = p.row < 0 ? objective_factor : lambda[p.row];
    if (convex_signs && p.row >= 0) {
      const Row& row = problem_.rows()[p.row];
      if (row.lower == -kInf) weight = std::max(weight, 0.0);
      else if (row.upper == kInf) weight = std::min(weight, 0.0);
    }
    if (weight == 0.0) continue;
    const int k = p.term->arity();
    for (int i = 0; i < k; ++i) local[i] = x[p.term->var[i]];
    p.term->eval(local, nullptr, h);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j <= i; ++j) values[p.hess[pair_index(i, j)]] += weight * h[i * k + j];
  }
}

}  // namespace nlp
}  // namespace uav_relay_planner
