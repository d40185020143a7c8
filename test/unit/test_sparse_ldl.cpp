// The sparse LDL^T that Ipopt uses as its "ma27" (nlp/sparse_ldl.h), driven through MA27's entry
// points exactly as Ipopt's Ma27TSolverInterface drives them, against a dense Eigen reference on
// the matrices Ipopt factors here: quasi-definite KKT systems [H + d I, J^T; J, -e I].
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <map>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "uav_relay_planner/nlp/sparse_ldl_kernel.h"

namespace uav_relay_planner {
namespace {

namespace ma27 = nlp::ma27;

// A symmetric matrix as MA27 receives it: 1-based triplets, either triangle, repeats summed.
struct Triplets {
  int n = 0;
  std::vector<int> irn, icn;
  std::vector<double> values;

  void add(int row, int col, double value) {
    irn.push_back(row + 1);
    icn.push_back(col + 1);
    values.push_back(value);
  }
  int nz() const { return static_cast<int>(values.size()); }

  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
    for (int p = 0; p < nz(); ++p) {
      const int r = irn[p] - 1, c = icn[p] - 1;
      k(r, c) += values[p];
      if (r != c) k(c, r) += values[p];
    }
    return k;
  }
};

// The lower triangle of a symmetric matrix, entry by entry; written out as triplets in a random
// triangle each, some split into two repeated triplets that sum to the entry.
using LowerEntries = std::map<std::pair<int, int>, double>;  // (row, col) with row >= col

Triplets scatter(int n, const LowerEntries& entries, double split_probability, std::mt19937& rng) {
  std::bernoulli_distribution upper(0.5), split(split_probability);
  std::uniform_real_distribution<double> share(0.2, 0.8);
  Triplets t;
  t.n = n;
  for (const auto& [at, value] : entries) {
    const auto [r, c] = upper(rng) ? std::make_pair(at.second, at.first) : at;
    if (split(rng)) {
      const double first = share(rng) * value;
      t.add(r, c, first);
      t.add(c, r, value - first);  // the other triangle: still the same entry
    } else {
      t.add(r, c, value);
    }
  }
  return t;
}

// [H + d I, J^T; J, -e I] with H sparse and diagonally dominant (so H + d I is positive definite)
// and J sparse with at least one entry per row: quasi-definite, so it has n_x positive and m
// negative eigenvalues and an LDL^T in every symmetric order.
LowerEntries random_kkt_entries(int variables, int constraints, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0), primal_reg(1e-8, 1.0), dual_reg(1e-8, 1e-2);
  std::uniform_int_distribution<int> variable(0, variables - 1), per_row(1, 4);
  LowerEntries e;
  std::vector<double> row_sum(variables, 0.0);
  for (int i = 0; i < variables; ++i) {
    for (int k = 0; k < 2; ++k) {
      const int j = variable(rng);
      if (j == i) continue;
      const double h = value(rng);
      e[{std::max(i, j), std::min(i, j)}] += h;
      row_sum[i] += std::abs(h);
      row_sum[j] += std::abs(h);
    }
  }
  for (int i = 0; i < variables; ++i) e[{i, i}] = row_sum[i] + primal_reg(rng);
  for (int r = 0; r < constraints; ++r) {
    const int row = variables + r;
    for (int k = per_row(rng); k > 0; --k) e[{row, variable(rng)}] += value(rng);
    e[{row, row}] = -dual_reg(rng);
  }
  return e;
}

Triplets random_kkt(int variables, int constraints, unsigned seed, double split_probability = 0.3) {
  std::mt19937 rng(seed + 1000);
  return scatter(variables + constraints, random_kkt_entries(variables, constraints, seed), split_probability, rng);
}

// MA27AD, then MA27BD with exactly the sizes the analysis asked for (Ipopt's ma27_*_init_factor
// 1.0), as Ipopt's Ma27TSolverInterface calls them; MA27CD per right-hand side.
struct Factorisation {
  int n = 0, nz = 0;
  int analysis_flag = 0;
  int flag = 0;   // INFO(1) after MA27BD
  int error = 0;  // INFO(2)
  int negative_pivots = 0;
  std::vector<int> ikeep, iw;
  std::vector<double> a;
  int maxfrt = 0;

  std::vector<double> solve(std::vector<double> rhs) {
    std::vector<double> w(std::max(maxfrt, 1));
    int la = static_cast<int>(a.size()), liw = static_cast<int>(iw.size()), iw1 = 0, nsteps = 1, icntl[30];
    double cntl[5];
    ma27::init(icntl, cntl);
    ma27::solve(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, rhs.data(), &iw1, &nsteps, icntl, cntl);
    return rhs;
  }
};

struct Analysis {
  int flag = 0, error = 0, reals = 0, ints = 0;
  std::vector<int> ikeep;
};

Analysis analyse(const Triplets& t) {
  int n = t.n, nz = t.nz(), liw = 0, iw1 = 0, nsteps = 0, iflag = 0, icntl[30], info[ma27::kInfoSize];
  double cntl[5], ops = 0.0;
  ma27::init(icntl, cntl);
  Analysis out;
  out.ikeep.assign(3 * std::max(n, 1), 0);
  ma27::analyse(&n, &nz, t.irn.data(), t.icn.data(), nullptr, &liw, out.ikeep.data(), &iw1, &nsteps, &iflag, icntl,
                cntl, info, &ops);
  out.flag = info[ma27::kInfoFlag];
  out.error = info[ma27::kInfoError];
  out.reals = info[ma27::kInfoRealsNeeded];
  out.ints = info[ma27::kInfoIntsNeeded];
  return out;
}

Factorisation factorise(const Triplets& t, int spare_reals = 0, int spare_ints = 0) {
  const Analysis an = analyse(t);
  Factorisation f;
  f.n = t.n;
  f.nz = t.nz();
  f.analysis_flag = an.flag;
  if (an.flag != ma27::kFlagOk) return f;
  f.ikeep = an.ikeep;
  f.a.assign(std::max(an.reals + spare_reals, f.nz), 0.0);
  f.iw.assign(std::max(an.ints + spare_ints, 1), 0);
  std::copy(t.values.begin(), t.values.end(), f.a.begin());
  int la = static_cast<int>(f.a.size()), liw = static_cast<int>(f.iw.size()), nsteps = 1, iw1 = 0,
      icntl[30], info[ma27::kInfoSize];
  double cntl[5];
  ma27::init(icntl, cntl);
  ma27::factor(&f.n, &f.nz, t.irn.data(), t.icn.data(), f.a.data(), &la, f.iw.data(), &liw, f.ikeep.data(), &nsteps,
               &f.maxfrt, &iw1, icntl, cntl, info);
  f.flag = info[ma27::kInfoFlag];
  f.error = info[ma27::kInfoError];
  f.negative_pivots = info[ma27::kInfoNegativePivots];
  return f;
}

std::vector<double> random_rhs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<double> b(n);
  for (double& v : b) v = value(rng);
  return b;
}

Eigen::Map<const Eigen::VectorXd> as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// ||K x - b|| / (||K|| ||x|| + ||b||): backward error, a few machine epsilons for a stable solve
// (up to 9e-15 measured on these matrices, whose regularisations go down to 1e-8); a wrong factor
// gives O(1).
constexpr double kBackwardErrorBound = 1e-12;
double relative_residual(const Eigen::MatrixXd& k, const std::vector<double>& x, const std::vector<double>& b) {
  return (k * as_vector(x) - as_vector(b)).norm() / (k.norm() * as_vector(x).norm() + as_vector(b).norm());
}

int negative_eigenvalues(const Eigen::MatrixXd& k) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

// A fresh thread starts with an empty analysis cache (it is thread_local).
void in_fresh_thread(const std::function<void()>& body) { std::thread(body).join(); }

struct KktSize {
  int variables, constraints;
};
const std::vector<KktSize> kKktSizes = {{1, 1}, {3, 2}, {20, 10}, {80, 60}, {200, 150}, {400, 400}};

// Claim: on a quasi-definite KKT matrix the factorisation solves K x = b to a backward error of
// a few machine epsilons and agrees with Eigen's dense LDL^T (to 2e-13 relative, measured).
TEST(SparseLdl, SolvesQuasiDefiniteKktSystemsLikeDenseLdlt) {
  for (const KktSize& size : kKktSizes) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Triplets t = random_kkt(size.variables, size.constraints, seed);
      const Eigen::MatrixXd k = t.dense();
      Factorisation f = factorise(t);
      ASSERT_EQ(f.flag, ma27::kFlagOk) << size.variables << "+" << size.constraints << " seed " << seed
                                       << ": INFO(2) = " << f.error;
      const std::vector<double> b = random_rhs(t.n, seed);
      const std::vector<double> x = f.solve(b);
      const Eigen::VectorXd x_dense = k.ldlt().solve(as_vector(b));
      EXPECT_LT(relative_residual(k, x, b), kBackwardErrorBound)
          << size.variables << "+" << size.constraints << " seed " << seed;
      EXPECT_LT((as_vector(x) - x_dense).norm(), 1e-8 * x_dense.norm())  // forward error: conditioning
          << size.variables << "+" << size.constraints << " seed " << seed << ": sparse and dense solutions differ";
    }
  }
}

// Claim: INFO(15), which Ipopt reads as the number of negative eigenvalues, is the inertia of a
// quasi-definite KKT matrix: one negative eigenvalue per constraint row (Sylvester), as Eigen's
// dense eigenvalues count them.
TEST(SparseLdl, ReportsOneNegativePivotPerConstraintRow) {
  for (const KktSize& size : kKktSizes) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Triplets t = random_kkt(size.variables, size.constraints, seed);
      const Factorisation f = factorise(t);
      ASSERT_EQ(f.flag, ma27::kFlagOk) << size.variables << "+" << size.constraints << " seed " << seed;
      EXPECT_EQ(f.negative_pivots, size.constraints) << size.variables << "+" << size.constraints << " seed " << seed;
      if (t.n <= 200) {  // the dense eigenvalues of the bigger ones only cost time
        EXPECT_EQ(f.negative_pivots, negative_eigenvalues(t.dense()))
            << size.variables << "+" << size.constraints << " seed " << seed << ": inertia against eigenvalues";
      }
    }
  }
}

// Claim: an indefinite matrix that is not quasi-definite still gets its inertia right when no
// pivot vanishes: diag(2, -3, 5, -7, -1) under a dense symmetric coupling, negative count from
// the eigenvalues.
TEST(SparseLdl, InertiaOfAGeneralNonsingularMatrixMatchesItsEigenvalues) {
  Triplets t;
  t.n = 5;
  const double diagonal[] = {2.0, -3.0, 5.0, -7.0, -1.0};
  for (int i = 0; i < 5; ++i) {
    t.add(i, i, diagonal[i]);
    for (int j = 0; j < i; ++j) t.add(i, j, 0.1 * (i + 1) - 0.05 * j);
  }
  const Factorisation f = factorise(t);
  ASSERT_EQ(f.flag, ma27::kFlagOk);
  EXPECT_EQ(f.negative_pivots, negative_eigenvalues(t.dense()));
}

// Claim: repeated triplets are summed and an entry may be given in either triangle: the same
// KKT matrix written upper-only, lower-only, and scattered (random triangles, entries split in
// two) gives the same solution to rounding.
TEST(SparseLdl, SumsRepeatedTripletsFromEitherTriangle) {
  const LowerEntries entries = random_kkt_entries(60, 40, 7);
  const int n = 100;
  Triplets lower, upper;
  lower.n = upper.n = n;
  for (const auto& [at, value] : entries) {
    lower.add(at.first, at.second, value);
    upper.add(at.second, at.first, value);
  }
  std::mt19937 rng(7);
  const Triplets scattered = scatter(n, entries, 0.8, rng);
  ASSERT_GT(scattered.nz(), lower.nz() + 20) << "the scattered copy must repeat entries";
  const std::vector<double> b = random_rhs(n, 7);
  const Eigen::MatrixXd k = lower.dense();
  ASSERT_LT((upper.dense() - k).norm(), 1e-15 * k.norm());
  ASSERT_LT((scattered.dense() - k).norm(), 1e-14 * k.norm());
  const Eigen::VectorXd reference = k.ldlt().solve(as_vector(b));
  for (const Triplets* t : std::initializer_list<const Triplets*>{&lower, &upper, &scattered}) {
    Factorisation f = factorise(*t);
    ASSERT_EQ(f.flag, ma27::kFlagOk);
    const std::vector<double> x = f.solve(b);
    EXPECT_LT((as_vector(x) - reference).norm(), 1e-10 * reference.norm()) << "nz = " << t->nz();
    EXPECT_EQ(f.negative_pivots, 40) << "nz = " << t->nz();
  }
}

// Claim: a zero pivot is reported as MA27 reports a singular matrix, INFO(1) = -5 with the pivot
// in INFO(2): the flag on which Ipopt perturbs the diagonal and refactors.
TEST(SparseLdl, ReportsAZeroPivotAsSingular) {
  Triplets rank_one;  // [1 1; 1 1]
  rank_one.n = 2;
  rank_one.add(0, 0, 1.0);
  rank_one.add(1, 1, 1.0);
  rank_one.add(1, 0, 1.0);
  Triplets empty_column = random_kkt(10, 5, 3);  // row and column 16 of 16 hold nothing
  empty_column.n = 16;
  Triplets cancelled = random_kkt(10, 5, 4);  // row 16 holds only a diagonal whose repeats sum to zero
  cancelled.n = 16;
  cancelled.add(15, 15, 0.75);
  cancelled.add(15, 15, -0.75);
  Triplets zero_diagonal;  // [0 1; 1 0]: nonsingular, but needs MA27's 2 x 2 pivots, which we do not do
  zero_diagonal.n = 2;
  zero_diagonal.add(1, 0, 1.0);
  for (const auto& [name, t] : {std::make_pair("rank one", &rank_one), std::make_pair("empty column", &empty_column),
                                std::make_pair("cancelled diagonal", &cancelled),
                                std::make_pair("zero diagonal", &zero_diagonal)}) {
    const Factorisation f = factorise(*t);
    ASSERT_EQ(f.analysis_flag, ma27::kFlagOk) << name;
    EXPECT_EQ(f.flag, ma27::kFlagSingular) << name;
    EXPECT_GE(f.error, 1) << name << ": INFO(2) names the pivot, 1-based";
    EXPECT_LE(f.error, t->n) << name;
  }
}

// Claim: a NaN in the matrix is a singular answer too, not a factor Ipopt would trust.
TEST(SparseLdl, ReportsANonFinitePivotAsSingular) {
  Triplets t = random_kkt(10, 5, 5);
  t.add(4, 4, std::nan(""));
  EXPECT_EQ(factorise(t).flag, ma27::kFlagSingular);
}

// Claim: MA27's memory protocol: with one integer or one real too few, MA27BD answers -3 / -4
// and names the size it needs in INFO(2), which is what the analysis asked for.
TEST(SparseLdl, AsksForMoreMemoryAsMa27Does) {
  const Triplets t = random_kkt(30, 20, 6);
  const Analysis an = analyse(t);
  ASSERT_EQ(an.flag, ma27::kFlagOk);
  const Factorisation short_iw = factorise(t, 0, -1);
  EXPECT_EQ(short_iw.flag, ma27::kFlagIwTooSmall);
  EXPECT_EQ(short_iw.error, an.ints);
  const Factorisation short_a = factorise(t, -1, 0);
  EXPECT_EQ(short_a.flag, ma27::kFlagATooSmall);
  EXPECT_EQ(short_a.error, an.reals);
}

// Claim: bad input to the analysis is refused with MA27's flags: N < 1 is -1, NZ < 0 is -2.
TEST(SparseLdl, RefusesABadOrderOrEntryCount) {
  Triplets no_rows;
  EXPECT_EQ(analyse(no_rows).flag, ma27::kFlagBadOrder);
  Triplets t = random_kkt(3, 2, 1);
  int n = t.n, nz = -1, liw = 0, iw1 = 0, nsteps = 0, iflag = 0, icntl[30], info[ma27::kInfoSize];
  double cntl[5], ops = 0.0;
  std::vector<int> ikeep(3 * n);
  ma27::analyse(&n, &nz, t.irn.data(), t.icn.data(), nullptr, &liw, ikeep.data(), &iw1, &nsteps, &iflag, icntl, cntl,
                info, &ops);
  EXPECT_EQ(info[ma27::kInfoFlag], ma27::kFlagBadEntryCount);
}

// Claim: the analysis cache returns, for a pattern it holds, exactly what a fresh analysis
// computes, and does not grow when the pattern comes again.
TEST(SparseLdlCache, SamePatternTwiceGivesTheSameAnalysis) {
  const Triplets t = random_kkt(50, 30, 8);
  Analysis fresh;
  in_fresh_thread([&] { fresh = analyse(t); });
  in_fresh_thread([&] {
    const Analysis first = analyse(t);
    EXPECT_EQ(ma27::cached_patterns(), 1u);
    const Analysis second = analyse(t);
    EXPECT_EQ(ma27::cached_patterns(), 1u) << "the second analysis must be a hit";
    EXPECT_EQ(second.ikeep, first.ikeep);
    EXPECT_EQ(second.reals, first.reals);
    EXPECT_EQ(second.ints, first.ints);
    EXPECT_EQ(first.ikeep, fresh.ikeep) << "the cached analysis differs from a fresh one";
  });
}

// Claim: a different pattern with the same N and NZ is not mistaken for a cached one: its
// analysis is its own (as in an empty cache) and its factorisation solves its own system.
TEST(SparseLdlCache, SameSizeDifferentPatternIsNotConfused) {
  const Triplets p = random_kkt(40, 25, 9, 0.0);
  Triplets q = p;
  // Move one Jacobian entry to another column: same N, same NZ, another pattern.
  for (int e = q.nz() - 1; e >= 0; --e) {
    const int r = std::max(q.irn[e], q.icn[e]), c = std::min(q.irn[e], q.icn[e]);
    if (r > 40 && c <= 40) {
      const int moved = c % 40 + 1;
      bool taken = false;
      for (int f = 0; f < q.nz(); ++f)
        taken |= std::max(q.irn[f], q.icn[f]) == r && std::min(q.irn[f], q.icn[f]) == moved;
      if (taken) continue;
      q.irn[e] = r;
      q.icn[e] = moved;
      break;
    }
  }
  ASSERT_EQ(q.nz(), p.nz());
  ASSERT_NE(q.icn, p.icn) << "the test needs a second pattern";
  Analysis p_fresh, q_fresh;
  in_fresh_thread([&] { p_fresh = analyse(p); });
  in_fresh_thread([&] { q_fresh = analyse(q); });
  ASSERT_NE(p_fresh.ikeep, q_fresh.ikeep) << "the two patterns must have different analyses for this test";
  in_fresh_thread([&] {
    analyse(p);
    const Analysis q_after_p = analyse(q);
    EXPECT_EQ(ma27::cached_patterns(), 2u);
    EXPECT_EQ(q_after_p.ikeep, q_fresh.ikeep) << "q got p's analysis";
    Factorisation f = factorise(q);
    ASSERT_EQ(f.flag, ma27::kFlagOk);
    const std::vector<double> b = random_rhs(q.n, 9);
    EXPECT_LT(relative_residual(q.dense(), f.solve(b), b), kBackwardErrorBound);
  });
}

// Claim: with more patterns than the cache holds, it keeps the most recent kCachedPatterns, and
// every analysis (hit, miss or evicted and recomputed) is the one an empty cache gives.
TEST(SparseLdlCache, MorePatternsThanItHoldsStayCorrect) {
  const size_t patterns = ma27::kCachedPatterns + 2;
  std::vector<Triplets> kkts;
  std::vector<Analysis> fresh(patterns);
  for (size_t i = 0; i < patterns; ++i) kkts.push_back(random_kkt(30, 20, 20 + static_cast<unsigned>(i), 0.0));
  for (size_t i = 0; i < patterns; ++i) in_fresh_thread([&] { fresh[i] = analyse(kkts[i]); });
  in_fresh_thread([&] {
    for (int round = 0; round < 2; ++round) {
      for (size_t i = 0; i < patterns; ++i) {
        EXPECT_EQ(analyse(kkts[i]).ikeep, fresh[i].ikeep) << "round " << round << ", pattern " << i;
        EXPECT_EQ(ma27::cached_patterns(), std::min(round * patterns + i + 1, ma27::kCachedPatterns));
        Factorisation f = factorise(kkts[i]);
        ASSERT_EQ(f.flag, ma27::kFlagOk);
        const std::vector<double> b = random_rhs(kkts[i].n, 30);
        EXPECT_LT(relative_residual(kkts[i].dense(), f.solve(b), b), kBackwardErrorBound)
            << "round " << round << ", pattern " << i;
      }
    }
  });
}

// Claim: a pattern too big for the cache's bound is analysed but not stored.
TEST(SparseLdlCache, DoesNotStoreAPatternBeyondItsBound) {
  Triplets diagonal;
  diagonal.n = static_cast<int>(ma27::kMaxCachedIntsPerPattern / 5) + 1;  // 3 N + 2 NZ > the bound
  for (int i = 0; i < diagonal.n; ++i) diagonal.add(i, i, 1.0 + i % 3);
  in_fresh_thread([&] {
    EXPECT_EQ(analyse(diagonal).flag, ma27::kFlagOk);
    EXPECT_EQ(ma27::cached_patterns(), 0u);
  });
}

}  // namespace
}  // namespace uav_relay_planner
