// A sparse LDL^T factorisation for Ipopt's KKT systems, plugged into Ipopt as its "ma27" solver.
//
// Debian's Ipopt 3.11 ships only the sequential MUMPS, whose per-front overhead dominates on our
// banded KKT systems (measured with callgrind on the paper scenario, N = 100: ~15 M instructions per
// factorisation and ~6 M per solve of a 1600 x 1600 system with a few thousand nonzeros). Ipopt
// 3.11 lets a program supply the four MA27 routines at run time (LSL_setMA27 in HSLLoader.h), so
// sparse_ldl.cpp implements MA27's calling protocol on top of
//   - an approximate minimum degree ordering (Eigen's AMD) computed once per structure, and
//   - an up-looking LDL^T factorisation without pivoting (the elimination tree and the column
//     counts come from the analysis; every factorisation is then a fixed amount of work): the
//     algorithm of SuiteSparse LDL (ldl_symbolic / ldl_numeric / ldl_*solve), transcribed.
// SuiteSparse itself (libsuitesparse-dev's libldl and libamd) was measured in this place and not
// taken: with Eigen's order its ldl_numeric gives the same plans bit for bit but is slower; its
// amd_order gives less fill but changes the plans' last digits, which moved two nonconvex
// joint-NLP outcomes (README "Benchmark", "The LDL^T on SuiteSparse").
// Ipopt's KKT matrices here are [W + Sigma_x + d_w I, J^T; J, -d_c I] with every row an inequality
// (each constraint has a slack with a positive diagonal, which AMD eliminates first), so pivoting
// is not needed for existence; the inertia is the number of negative pivots (Sylvester), and an
// exactly zero or non-finite pivot is reported as a singular matrix (MA27's INFO(1) = -5), after
// which Ipopt perturbs the diagonal as it does for MA27. A matrix that needs MA27's 2 x 2 pivots
// (a zero diagonal that elimination does not fill) is reported singular too, never factored wrong.
// Ipopt's iterative refinement on the full KKT system checks every solution's residual.
//
// State. The factor itself lives in the arrays Ipopt hands to MA27 (IKEEP after the analysis; IW
// and A after the factorisation). The one piece of state of its own is the analysis cache: Ipopt
// analyses the pattern once per solve and AO solves the same few subproblem patterns dozens of
// times, so each thread keeps (thread_local) the analyses of the last 4 patterns it saw, most
// recent first. An entry is keyed by the whole pattern (N, NZ and the IRN/ICN arrays, compared
// entry for entry, not by a hash) and holds a copy of the pattern and of IKEEP: 2 NZ + 3 N ints. A
// pattern above 262144 such ints (1 MiB) is never stored, so the cache holds at most 4 MiB per
// thread, freed when the thread ends. A hit copies the stored IKEEP, so a factorisation is the
// same bit for bit with or without the cache. sparse_ldl_kernel.h exposes the entry points and the
// cache's size for tests.
//
// Process-wide hook. LSL_setMA27 sets Ipopt's MA27 function pointers for the whole process: once
// install_sparse_ldl() has run, every Ipopt solve in this process that selects linear_solver
// "ma27", ours or any other library's, gets this factorisation instead of HSL's MA27 (Ipopt's
// output still says "ma27"). A program that also loads the real HSL MA27 through Ipopt must not
// call install_sparse_ldl() (use IpoptOptions::linear_solver = "mumps" for this package's solves).
#pragma once

namespace uav_relay_planner {
namespace nlp {

// Makes Ipopt's linear_solver "ma27" use the factorisation above, for the whole process
// (idempotent, thread-safe). nlp::solve() calls it when IpoptOptions::linear_solver is "ldl".
void install_sparse_ldl();

}  // namespace nlp
}  // namespace uav_relay_planner
