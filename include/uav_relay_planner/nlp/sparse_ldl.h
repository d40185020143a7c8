// A sparse LDL^T factorisation for Ipopt's KKT systems, plugged into Ipopt as its "ma27" solver.
//
// Debian's Ipopt 3.11 ships only the sequential MUMPS, whose per-front overhead dominates on our
// banded KKT systems (measured with callgrind on the paper scenario, N = 100: ~15 M instructions per
// factorisation and ~6 M per solve of a 1600 x 1600 system with a few thousand nonzeros). Ipopt
// 3.11 lets a program supply the four MA27 routines at run time (LSL_setMA27 in HSLLoader.h), so
// this file implements MA27's calling protocol on top of
//   - an approximate minimum degree ordering (Eigen's AMD) computed once per structure, and
//   - an up-looking LDL^T factorisation without pivoting (the elimination tree and the column
//     counts come from the analysis; every factorisation is then a fixed amount of work).
// Ipopt's KKT matrices here are [W + Sigma_x + d_w I, J^T; J, -d_c I] with every row an inequality
// (each constraint has a slack with a positive diagonal, which AMD eliminates first), so pivoting
// is not needed for existence; the inertia is the number of negative pivots (Sylvester), and an
// exactly zero or non-finite pivot is reported as a singular matrix, after which Ipopt perturbs the
// diagonal as it does for MA27. Ipopt's iterative refinement on the full KKT system checks every
// solution's residual.
//
// Everything the factor needs lives in the arrays Ipopt hands to MA27 (IKEEP after the analysis;
// IW and A after the factorisation), so the routines keep no state of their own.
#pragma once

namespace uav_relay_planner {
namespace nlp {

// Makes Ipopt's linear_solver "ma27" use the factorisation above (idempotent, thread-safe).
void install_sparse_ldl();

}  // namespace nlp
}  // namespace uav_relay_planner
