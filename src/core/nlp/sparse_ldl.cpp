#include "uav_relay_planner/nlp/sparse_ldl.h"

#include "uav_relay_planner/nlp/sparse_ldl_kernel.h"

#include <HSLLoader.h>
extern "C" {
#include <ldl.h>  // SuiteSparse LDL's header has no extern "C" of its own
}

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <type_traits>
#include <vector>

namespace uav_relay_planner {
namespace nlp {
namespace ma27 {

// MA27 passes Fortran integers; the kernel header spells them int, and SuiteSparse's ldl_* (not
// ldl_l_*) take int.
static_assert(std::is_same<ipfint, int>::value, "Ipopt's Fortran integer must be int for ldl_*");
using Int = int;

namespace {

// Layout of IW after a factorisation (written by factor(), read by solve()).
struct IwLayout {
  static constexpr Int kHeader = 4;  // n, nz, nnz(L), unused
  Int n, nz, nnz_l;
  Int order() const { return kHeader; }              // order[k] = original index of pivot k (LDL's P)
  Int lp() const { return order() + n; }             // column pointers of L (n + 1)
  Int li() const { return lp() + n + 1; }            // row indices of L (nnz_l)
  Int cp() const { return li() + nnz_l; }            // permuted upper triangle: column pointers (n + 1)
  Int ci() const { return cp() + n + 1; }            //   row indices (nz)
  Int flag() const { return ci() + nz; }             // ldl_numeric's work (n)
  Int pattern() const { return flag() + n; }         // ldl_numeric's work (n)
  Int lnz() const { return pattern() + n; }          // ldl_numeric's Lnz: entries of L per column (n)
  Int size() const { return lnz() + n; }
};

// Layout of A: Ipopt's values first, then the permuted upper triangle's values, L, D and a work vector.
struct ALayout {
  Int n, nz, nnz_l;
  Int cx() const { return nz; }
  Int lx() const { return cx() + nz; }
  Int d() const { return lx() + nnz_l; }
  Int y() const { return d() + n; }
  Int size() const { return y() + n; }
};

// IKEEP (3n) after the analysis: the inverse ordering, the elimination tree and L's column counts.
struct Ikeep {
  Int* pinv;    // original index -> pivot position
  Int* parent;  // elimination tree of the permuted matrix (-1 at roots)
  Int* counts;  // nonzeros below the diagonal in each column of L
  Ikeep(Int* ikeep, Int n) : pinv(ikeep), parent(ikeep + n), counts(ikeep + 2 * n) {}
};

bool valid(Int i, Int n) { return i >= 1 && i <= n; }

// Permuted upper triangle in compressed columns (LDL's input with P = NULL): entry p of the
// triplets goes to column max(pinv[r], pinv[c]), row min(...); repeats stay separate entries
// (ldl_symbolic and ldl_numeric sum them). Out-of-range triplets are skipped, as MA27 does. With
// values, cx receives them in the same order (one pass: the factorisation rebuilds this each time).
void permuted_upper(Int n, Int nz, const Int* irn, const Int* icn, const Int* pinv, Int* cp, Int* ci,
                    const double* values = nullptr, double* cx = nullptr) {
  std::fill(cp, cp + n + 1, 0);
  for (Int p = 0; p < nz; ++p) {
    if (!valid(irn[p], n) || !valid(icn[p], n)) continue;
    ++cp[std::max(pinv[irn[p] - 1], pinv[icn[p] - 1]) + 1];
  }
  for (Int k = 0; k < n; ++k) cp[k + 1] += cp[k];
  // cp[k] is used as the fill position of column k, then restored.
  for (Int p = 0; p < nz; ++p) {
    if (!valid(irn[p], n) || !valid(icn[p], n)) continue;
    const Int a = pinv[irn[p] - 1], b = pinv[icn[p] - 1];
    const Int col = std::max(a, b);
    const Int q = cp[col]++;
    ci[q] = std::min(a, b);
    if (values) cx[q] = values[p];
  }
  for (Int k = n; k > 0; --k) cp[k] = cp[k - 1];
  cp[0] = 0;
}

void set_info(Int* info, Int flag, Int error) {
  std::fill(info, info + kInfoSize, 0);
  info[kInfoFlag] = flag;
  info[kInfoError] = error;
}

Int l_nonzeros(Int n, const Int* counts) {
  long long total = 0;
  for (Int k = 0; k < n; ++k) total += counts[k];
  return static_cast<Int>(total);
}

// Approximate minimum degree (Eigen's AMDOrdering) on the symmetric pattern of the triplets. Eigen's
// AMD needs every diagonal entry: without them it returned the identity on an arrow matrix.
// SuiteSparse's amd_order was measured in its place (README "Benchmark"): less fill, but a
// different order changes the plans' last digits, and that moved two nonconvex joint-NLP outcomes.
void amd_pinv(Int n, Int nz, const Int* irn, const Int* icn, Int* pinv) {
  std::vector<Eigen::Triplet<double, Int>> entries;
  entries.reserve(2 * static_cast<size_t>(nz) + n);
  for (Int i = 0; i < n; ++i) entries.emplace_back(i, i, 1.0);
  for (Int p = 0; p < nz; ++p) {
    if (!valid(irn[p], n) || !valid(icn[p], n) || irn[p] == icn[p]) continue;
    entries.emplace_back(irn[p] - 1, icn[p] - 1, 1.0);
    entries.emplace_back(icn[p] - 1, irn[p] - 1, 1.0);
  }
  Eigen::SparseMatrix<double, Eigen::ColMajor, Int> pattern(n, n);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::AMDOrdering<Int> amd;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, Int> perm;
  amd(pattern, perm);
  for (Int k = 0; k < n; ++k) pinv[perm.indices()[k]] = k;
}

// MA27AD without the cache: ordering (Eigen's AMD) and symbolic analysis (ldl_symbolic). IKEEP receives
// pinv, the elimination tree and the column counts of L; INFO(5)/INFO(6) the sizes of A and IW.
void analyse_pattern(Int n, Int nz, const Int* irn, const Int* icn, Int* ikeep, Int* info, double* ops) {
  set_info(info, kFlagOk, 0);
  *ops = 0.0;
  if (n < 1) return set_info(info, kFlagBadOrder, n);
  if (nz < 0) return set_info(info, kFlagBadEntryCount, nz);
  const Ikeep keep(ikeep, n);
  amd_pinv(n, nz, irn, icn, keep.pinv);
  std::vector<Int> cp(n + 1), ci(std::max<Int>(nz, 1)), lp(n + 1), flag(n);
  permuted_upper(n, nz, irn, icn, keep.pinv, cp.data(), ci.data());
  ldl_symbolic(n, cp.data(), ci.data(), lp.data(), keep.parent, keep.counts, flag.data(), nullptr, nullptr);
  const long long nnz_l = lp[n];
  if (nnz_l + 4LL * nz + 8LL * n > 0x7fffffffLL) return set_info(info, kFlagATooSmall, 0);  // sizes must fit an Int
  const IwLayout iw{n, nz, static_cast<Int>(nnz_l)};
  const ALayout a{n, nz, static_cast<Int>(nnz_l)};
  info[kInfoRealsNeeded] = a.size();
  info[kInfoIntsNeeded] = iw.size();
  double flops = 0.0;
  for (Int k = 0; k < n; ++k) flops += static_cast<double>(keep.counts[k]) * keep.counts[k];
  *ops = flops;
}

// The analysis depends only on the pattern, and AO hands Ipopt the same subproblem pattern dozens
// of times per run (each solve analyses once): the last kCachedPatterns patterns are kept per
// thread, keyed by (N, NZ, IRN, ICN) compared entry for entry, and a hit copies the stored IKEEP,
// so the factorisation is the same bit for bit. A pattern bigger than kMaxCachedIntsPerPattern is
// not stored, so a huge solve leaves no lasting memory behind.
struct CachedAnalysis {
  std::vector<Int> irn, icn, ikeep;
  Int reals = 0, ints = 0;
  double ops = 0.0;
};

thread_local std::vector<CachedAnalysis> analysis_cache;  // most recent first

const CachedAnalysis* find_analysis(Int n, Int nz, const Int* irn, const Int* icn) {
  for (size_t i = 0; i < analysis_cache.size(); ++i) {
    const CachedAnalysis& c = analysis_cache[i];
    if (c.ikeep.size() != 3 * static_cast<size_t>(n) || c.irn.size() != static_cast<size_t>(nz)) continue;
    if (!std::equal(irn, irn + nz, c.irn.begin()) || !std::equal(icn, icn + nz, c.icn.begin())) continue;
    if (i > 0) std::rotate(analysis_cache.begin(), analysis_cache.begin() + i, analysis_cache.begin() + i + 1);
    return &analysis_cache.front();
  }
  return nullptr;
}

void remember_analysis(Int n, Int nz, const Int* irn, const Int* icn, const Int* ikeep, const Int* info, double ops) {
  const size_t ints = 2 * static_cast<size_t>(nz) + 3 * static_cast<size_t>(n);
  if (ints > kMaxCachedIntsPerPattern) return;
  CachedAnalysis c;
  c.irn.assign(irn, irn + nz);
  c.icn.assign(icn, icn + nz);
  c.ikeep.assign(ikeep, ikeep + 3 * static_cast<size_t>(n));
  c.reals = info[kInfoRealsNeeded];
  c.ints = info[kInfoIntsNeeded];
  c.ops = ops;
  analysis_cache.insert(analysis_cache.begin(), std::move(c));
  if (analysis_cache.size() > kCachedPatterns) analysis_cache.pop_back();
}

// The pivots' verdict: the first zero or non-finite one among D[0..n) (0-based; n if there is
// none: ldl_numeric stops at an exactly zero pivot only, a NaN or an infinity would pass) and the
// number of negative ones before it (the inertia Ipopt reads).
struct PivotSigns {
  Int first_bad;
  Int negative;
};
PivotSigns pivot_signs(Int n, const double* d) {
  Int negative = 0;
  for (Int k = 0; k < n; ++k) {
    if (d[k] == 0.0 || !std::isfinite(d[k])) return {k, negative};
    negative += d[k] < 0.0;
  }
  return {n, negative};
}

}  // namespace

size_t cached_patterns() { return analysis_cache.size(); }

// MA27ID: default controls (only their shape matters here).
void init(Int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;
}

// MA27AD: the analysis, from the cache when this thread has seen the pattern.
void analyse(Int* N, Int* NZ, const Int* irn, const Int* icn, Int* /*iw*/, Int* /*liw*/, Int* ikeep, Int* /*iw1*/,
             Int* nsteps, Int* /*iflag*/, Int* /*icntl*/, double* /*cntl*/, Int* info, double* ops) {
  const Int n = *N, nz = *NZ;
  *nsteps = 1;
  if (n >= 1 && nz >= 0) {
    if (const CachedAnalysis* hit = find_analysis(n, nz, irn, icn)) {
      set_info(info, kFlagOk, 0);
      std::copy(hit->ikeep.begin(), hit->ikeep.end(), ikeep);
      info[kInfoRealsNeeded] = hit->reals;
      info[kInfoIntsNeeded] = hit->ints;
      *ops = hit->ops;
      return;
    }
  }
  analyse_pattern(n, nz, irn, icn, ikeep, info, ops);
  if (info[kInfoFlag] == kFlagOk) remember_analysis(n, nz, irn, icn, ikeep, info, *ops);
}

// MA27BD: numerical factorisation P A P^T = L D L^T by ldl_numeric (up-looking, no pivoting).
void factor(Int* N, Int* NZ, const Int* irn, const Int* icn, double* A, Int* LA, Int* IW, Int* LIW, Int* ikeep,
            Int* /*nsteps*/, Int* maxfrt, Int* /*iw1*/, Int* /*icntl*/, double* /*cntl*/, Int* info) {
  const Int n = *N, nz = *NZ;
  const Ikeep keep(ikeep, n);
  const Int nnz_l = l_nonzeros(n, keep.counts);
  const IwLayout iw{n, nz, nnz_l};
  const ALayout al{n, nz, nnz_l};
  if (*LIW < iw.size()) return set_info(info, kFlagIwTooSmall, iw.size());
  if (*LA < al.size()) return set_info(info, kFlagATooSmall, al.size());
  set_info(info, kFlagOk, 0);
  *maxfrt = std::max<Int>(n, 1);
  IW[0] = n;
  IW[1] = nz;
  IW[2] = nnz_l;
  IW[3] = 0;
  Int* order = IW + iw.order();
  Int* lp = IW + iw.lp();
  Int* cp = IW + iw.cp();
  Int* ci = IW + iw.ci();
  double* cx = A + al.cx();
  double* d = A + al.d();
  for (Int k = 0; k < n; ++k) order[keep.pinv[k]] = k;
  lp[0] = 0;
  for (Int k = 0; k < n; ++k) lp[k + 1] = lp[k] + keep.counts[k];
  permuted_upper(n, nz, irn, icn, keep.pinv, cp, ci, A, cx);
  const Int factored = ldl_numeric(n, cp, ci, cx, lp, keep.parent, IW + iw.lnz(), IW + iw.li(), A + al.lx(), d,
                                   A + al.y(), IW + iw.pattern(), IW + iw.flag(), nullptr, nullptr);
  const PivotSigns pivots = pivot_signs(factored, d);
  if (pivots.first_bad < n) {
    // Zero pivot: MA27's "singular" answer; Ipopt then perturbs the diagonal and refactors.
    return set_info(info, kFlagSingular, pivots.first_bad + 1);
  }
  info[8] = nnz_l + n;  // INFO(9): reals in the factor
  info[9] = iw.size();  // INFO(10): integers
  info[kInfoNegativePivots] = pivots.negative;
}

// MA27CD: solve with the factor, RHS overwritten by the solution.
void solve(Int* /*N*/, double* A, Int* /*LA*/, Int* IW, Int* /*LIW*/, double* W, Int* /*maxfrt*/, double* rhs,
           Int* /*iw1*/, Int* /*nsteps*/, Int* /*icntl*/, double* /*cntl*/) {
  const IwLayout iw{IW[0], IW[1], IW[2]};
  const ALayout al{IW[0], IW[1], IW[2]};
  const Int n = iw.n;
  Int* order = IW + iw.order();
  Int* lp = IW + iw.lp();
  Int* li = IW + iw.li();
  double* lx = A + al.lx();
  double* y = W;
  ldl_perm(n, y, rhs, order);  // y = P b
  ldl_lsolve(n, y, lp, li, lx);
  ldl_dsolve(n, y, A + al.d());
  ldl_ltsolve(n, y, lp, li, lx);
  ldl_permt(n, rhs, y, order);  // x = P^T y
}

}  // namespace ma27

void install_sparse_ldl() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27::analyse, &ma27::factor, &ma27::solve, &ma27::init); });
}

}  // namespace nlp
}  // namespace uav_relay_planner
