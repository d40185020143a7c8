// The four MA27 entry points that sparse_ldl.h hands to Ipopt, for tests and diagnostics.
//
// A library user does not call these: install_sparse_ldl() registers them with Ipopt. They are
// declared here so unit tests can drive the factorisation exactly as Ipopt's Ma27TSolverInterface
// does (MA27ID, then MA27AD once per pattern, MA27BD per matrix, MA27CD per right-hand side) and
// check what Ipopt reads back: INFO(1) (the flag), INFO(15) (the negative pivots, its inertia).
//
// Argument lists are MA27's (HSLLoader.h's ma27ad_t ... ma27id_t with ipfint = int; sparse_ldl.cpp
// checks that): Fortran integers, 1-based triplets (IRN[p], ICN[p]) naming either triangle, with
// repeated triplets summed. Arrays are the caller's and sized as MA27 sizes them:
//   - IKEEP: 3 N integers, written by analyse (the ordering, elimination tree, column counts of L);
//   - A: LA >= INFO(5) reals, IW: LIW >= INFO(6) integers, both from analyse's INFO; on entry to
//     factor, A(1..NZ) holds the values of the triplets; factor overwrites A and IW with the factor;
//   - W: N reals of work for solve (MAXFRT, written by factor, is N).
// IW1, NSTEPS, IFLAG, ICNTL, CNTL and OPS are accepted and ignored or filled with harmless values.
#pragma once

#include <cstddef>

namespace uav_relay_planner {
namespace nlp {
namespace ma27 {

// INFO positions (0-based: INFO(k) is info[k - 1]) that the routines fill and Ipopt reads.
constexpr int kInfoFlag = 0;            // INFO(1): 0 = success, negative = error (below)
constexpr int kInfoError = 1;           // INFO(2): the failing pivot (1-based) or the size needed
constexpr int kInfoRealsNeeded = 4;     // INFO(5): LA that factor needs
constexpr int kInfoIntsNeeded = 5;      // INFO(6): LIW that factor needs
constexpr int kInfoNegativePivots = 14; // INFO(15): negative eigenvalues (Sylvester: negative D)
constexpr int kInfoSize = 20;

// INFO(1) values (MA27's meanings, as Ipopt's Ma27TSolverInterface acts on them).
constexpr int kFlagOk = 0;
constexpr int kFlagBadOrder = -1;   // N < 1 (INFO(2) = N)
constexpr int kFlagBadEntryCount = -2;  // NZ < 0 (INFO(2) = NZ)
constexpr int kFlagIwTooSmall = -3; // LIW too small (INFO(2) = the LIW needed); Ipopt grows IW
constexpr int kFlagATooSmall = -4;  // LA too small (INFO(2) = the LA needed), or sizes overflow int
constexpr int kFlagSingular = -5;   // a zero or non-finite pivot; Ipopt perturbs the diagonal

void init(int* icntl, double* cntl);  // MA27ID
void analyse(int* n, int* nz, const int* irn, const int* icn, int* iw, int* liw, int* ikeep, int* iw1,
             int* nsteps, int* iflag, int* icntl, double* cntl, int* info, double* ops);  // MA27AD
void factor(int* n, int* nz, const int* irn, const int* icn, double* a, int* la, int* iw, int* liw, int* ikeep,
            int* nsteps, int* maxfrt, int* iw1, int* icntl, double* cntl, int* info);  // MA27BD
void solve(int* n, double* a, int* la, int* iw, int* liw, double* w, int* maxfrt, double* rhs, int* iw1,
           int* nsteps, int* icntl, double* cntl);  // MA27CD

// The analysis cache (see sparse_ldl.h): patterns held by the calling thread's cache, at most
// kCachedPatterns; a pattern whose cached copy would take more than kMaxCachedIntsPerPattern
// integers (2 NZ + 3 N) is analysed every time and never stored.
constexpr std::size_t kCachedPatterns = 4;
constexpr std::size_t kMaxCachedIntsPerPattern = (std::size_t{1} << 20) / kCachedPatterns;
std::size_t cached_patterns();

}  // namespace ma27
}  // namespace nlp
}  // namespace uav_relay_planner
