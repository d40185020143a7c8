#include "uav_relay_planner/nlp/sparse_ldl.h"

#include "uav_relay_planner/nlp/sparse_ldl_kernel.h"

#include <HSLLoader.h>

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

// MA27 passes Fortran integers (ipfint, spelled int in sparse_ldl_kernel.h) and 1-based triplets
// (IRN[p], ICN[p]) that may repeat (repeats are summed) and may name either triangle.
static_assert(std::is_same<ipfint, int>::value, "sparse_ldl_kernel.h declares MA27's integers as int");
using Int = ipfint;

namespace {

// Layout of IW after a factorisation (written by factor(), read by solve()).
struct IwLayout {
  static constexpr Int kHeader = 4;  // n, nz, nnz(L), unused
  Int n, nz, nnz_l;
  Int order() const { return kHeader; }              // order[k] = original index of pivot k
  Int lp() const { return order() + n; }             // column pointers of L (n + 1)
  Int li() const { return lp() + n + 1; }            // row indices of L (nnz_l)
  Int cp() const { return li() + nnz_l; }            // permuted upper triangle: column pointers (n + 1)
  Int ci() const { return cp() + n + 1; }            //   row indices (nz)
  Int cmap() const { return ci() + nz; }             //   position of each entry in A (nz)
  Int flag() const { return cmap() + nz; }           // work (n)
  Int pattern() const { return flag() + n; }         // work (n)
  Int count() const { return pattern() + n; }        // work: entries of L written per column (n)
  Int size() const { return count() + n; }
};

// Layout of A: Ipopt's values first, then L, D and a work vector.
struct ALayout {
  Int n, nz, nnz_l;
  Int lx() const { return nz; }
  Int d() const { return lx() + nnz_l; }
  Int y() const { return d() + n; }
  Int size() const { return y() + n; }
};

bool valid(Int i, Int n) { return i >= 1 && i <= n; }

// Permuted upper triangle in compressed columns: entry p of the triplets goes to column
// max(pinv[r], pinv[c]), row min(...).
void permuted_upper(Int n, Int nz, const Int* irn, const Int* icn, const Int* pinv, Int* cp, Int* ci, Int* cmap) {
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
    cmap[q] = p;
  }
  for (Int k = n; k > 0; --k) cp[k] = cp[k - 1];
  cp[0] = 0;
}

void set_info(Int* info, Int flag, Int error) {
  std::fill(info, info + kInfoSize, 0);
  info[kInfoFlag] = flag;
  info[kInfoError] = error;
}

Int l_nonzeros(Int n, const Int* ikeep) {
  long long total = 0;
  for (Int k = 0; k < n; ++k) total += ikeep[2 * n + k];
  return static_cast<Int>(total);
}

// MA27AD: ordering and symbolic analysis. IKEEP (3n) receives pinv (original -> pivot position),
// the elimination tree and the column counts of L; INFO(5)/INFO(6) the sizes of A and IW.
void analyse_pattern(const Int* N, const Int* NZ, const Int* irn, const Int* icn, Int* ikeep, Int* nsteps, Int* info,
                     double* ops) {
  const Int n = *N, nz = *NZ;
  set_info(info, 0, 0);
  *nsteps = 1;
  *ops = 0.0;
  if (n < 1) return set_info(info, kFlagBadOrder, n);
  if (nz < 0) return set_info(info, kFlagBadEntryCount, nz);
  // Approximate minimum degree on the symmetric pattern (Eigen's AMD needs every diagonal entry:
  // without them it returned the identity on an arrow matrix).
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
  Int* pinv = ikeep;
  Int* parent = ikeep + n;
  Int* counts = ikeep + 2 * n;
  for (Int k = 0; k < n; ++k) pinv[perm.indices()[k]] = k;
  // Elimination tree and column counts of L (the up-looking factorisation's row patterns).
  std::vector<Int> cp(n + 1), ci(nz), cmap(nz), flag(n);
  permuted_upper(n, nz, irn, icn, pinv, cp.data(), ci.data(), cmap.data());
  double flops = 0.0;
  for (Int k = 0; k < n; ++k) {
    parent[k] = -1;
    flag[k] = k;
    counts[k] = 0;
    for (Int p = cp[k]; p < cp[k + 1]; ++p) {
      for (Int i = ci[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++counts[i];
        flag[i] = k;
      }
    }
  }
  long long nnz_l = 0;
  for (Int k = 0; k < n; ++k) {
    nnz_l += counts[k];
    flops += static_cast<double>(counts[k]) * counts[k];
  }
  const IwLayout iw{n, nz, static_cast<Int>(nnz_l)};
  const ALayout a{n, nz, static_cast<Int>(nnz_l)};
  if (nnz_l + 4LL * nz + 8LL * n > 0x7fffffffLL) return set_info(info, kFlagATooSmall, 0);  // sizes must fit an Int
  info[kInfoRealsNeeded] = a.size();
  info[kInfoIntsNeeded] = iw.size();
  *ops = flops;
}

// The analysis depends only on the pattern, and AO hands Ipopt the same subproblem pattern dozens
// of times per run (each solve analyses once): the last kCachedPatterns patterns are kept per
// thread, keyed by (N, NZ, IRN, ICN) compared entry for entry, and a hit copies the stored IKEEP,
// so the factorisation is the same bit for bit. A pattern bigger than kMaxCachedIntsPerPattern is
// not stored, so a huge solve leaves no lasting memory behind (4 MiB of Int per thread at most).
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
  if (n >= 1 && nz >= 0) {
    if (const CachedAnalysis* hit = find_analysis(n, nz, irn, icn)) {
      set_info(info, kFlagOk, 0);
      *nsteps = 1;
      std::copy(hit->ikeep.begin(), hit->ikeep.end(), ikeep);
      info[kInfoRealsNeeded] = hit->reals;
      info[kInfoIntsNeeded] = hit->ints;
      *ops = hit->ops;
      return;
    }
  }
  analyse_pattern(N, NZ, irn, icn, ikeep, nsteps, info, ops);
  if (info[kInfoFlag] == kFlagOk) remember_analysis(n, nz, irn, icn, ikeep, info, *ops);
}

// MA27BD: numerical factorisation P A P^T = L D L^T (up-looking, no pivoting).
void factor(Int* N, Int* NZ, const Int* irn, const Int* icn, double* A, Int* LA, Int* IW, Int* LIW, Int* ikeep,
            Int* /*nsteps*/, Int* maxfrt, Int* /*iw1*/, Int* /*icntl*/, double* /*cntl*/, Int* info) {
  const Int n = *N, nz = *NZ;
  const Int nnz_l = l_nonzeros(n, ikeep);
  const IwLayout iw{n, nz, nnz_l};
  const ALayout al{n, nz, nnz_l};
  if (*LIW < iw.size()) return set_info(info, kFlagIwTooSmall, iw.size());
  if (*LA < al.size()) return set_info(info, kFlagATooSmall, al.size());
  set_info(info, kFlagOk, 0);
  *maxfrt = std::max<Int>(n, 1);
  const Int* pinv = ikeep;
  const Int* parent = ikeep + n;
  const Int* counts = ikeep + 2 * n;
  IW[0] = n;
  IW[1] = nz;
  IW[2] = nnz_l;
  IW[3] = 0;
  Int* order = IW + iw.order();
  Int* lp = IW + iw.lp();
  Int* li = IW + iw.li();
  Int* cp = IW + iw.cp();
  Int* ci = IW + iw.ci();
  Int* cmap = IW + iw.cmap();
  Int* flag = IW + iw.flag();
  Int* pattern = IW + iw.pattern();
  Int* count = IW + iw.count();
  double* lx = A + al.lx();
  double* d = A + al.d();
  double* y = A + al.y();
  for (Int k = 0; k < n; ++k) order[pinv[k]] = k;
  lp[0] = 0;
  for (Int k = 0; k < n; ++k) lp[k + 1] = lp[k] + counts[k];
  permuted_upper(n, nz, irn, icn, pinv, cp, ci, cmap);
  std::fill(y, y + n, 0.0);

  Int negative = 0;
  for (Int k = 0; k < n; ++k) {
    // Row k of L: solve L(0:k-1, 0:k-1) D y = A(0:k-1, k) over the pattern reached in the tree.
    y[k] = 0.0;
    Int top = n;
    flag[k] = k;
    count[k] = 0;
    for (Int p = cp[k]; p < cp[k + 1]; ++p) {
      Int i = ci[p];
      y[i] += A[cmap[p]];
      Int len = 0;
      for (; flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    double dk = y[k];
    y[k] = 0.0;
    for (; top < n; ++top) {
      const Int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const Int end = lp[i] + count[i];
      for (Int p = lp[i]; p < end; ++p) y[li[p]] -= lx[p] * yi;
      const double lki = yi / d[i];
      dk -= lki * yi;
      li[end] = k;
      lx[end] = lki;
      ++count[i];
    }
    if (dk == 0.0 || !std::isfinite(dk)) {
      // Zero pivot: MA27's "singular" answer; Ipopt then perturbs the diagonal and refactors.
      for (Int j = 0; j < n; ++j) y[j] = 0.0;
      return set_info(info, kFlagSingular, k + 1);
    }
    d[k] = dk;
    if (dk < 0.0) ++negative;
  }
  info[8] = nnz_l + n;   // INFO(9): reals in the factor
  info[9] = iw.size();   // INFO(10): integers
  info[kInfoNegativePivots] = negative;
}

// MA27CD: solve with the factor, RHS overwritten by the solution.
void solve(Int* /*N*/, double* A, Int* /*LA*/, Int* IW, Int* /*LIW*/, double* W, Int* /*maxfrt*/, double* rhs,
           Int* /*iw1*/, Int* /*nsteps*/, Int* /*icntl*/, double* /*cntl*/) {
  const IwLayout iw{IW[0], IW[1], IW[2]};
  const ALayout al{IW[0], IW[1], IW[2]};
  const Int n = iw.n;
  const Int* order = IW + iw.order();
  const Int* lp = IW + iw.lp();
  const Int* li = IW + iw.li();
  const double* lx = A + al.lx();
  const double* d = A + al.d();
  double* y = W;
  for (Int k = 0; k < n; ++k) y[k] = rhs[order[k]];
  for (Int j = 0; j < n; ++j) {
    const double yj = y[j];
    if (yj != 0.0)
      for (Int p = lp[j]; p < lp[j + 1]; ++p) y[li[p]] -= lx[p] * yj;
  }
  for (Int j = 0; j < n; ++j) y[j] /= d[j];
  for (Int j = n - 1; j >= 0; --j) {
    double yj = y[j];
    for (Int p = lp[j]; p < lp[j + 1]; ++p) yj -= lx[p] * y[li[p]];
    y[j] = yj;
  }
  for (Int k = 0; k < n; ++k) rhs[order[k]] = y[k];
}

}  // namespace ma27

void install_sparse_ldl() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&ma27::analyse, &ma27::factor, &ma27::solve, &ma27::init); });
}

}  // namespace nlp
}  // namespace uav_relay_planner
