// Multigrid-preconditioned conjugate gradients for the grid's K u = f (Amir, Aage & Lazarov
// 2014, "On multigrid-CG for efficient topology optimization"): matrix-free fine operator
// sum_e E_e KE, Galerkin coarse operators P^T K P with bilinear prolongation between nested node
// grids (built per coarse cell, 8x8 each), damped Jacobi smoothing in a symmetric V-cycle, a
// CHOLMOD factorisation on the coarsest grid, fixed dofs as zero rows/columns with unit diagonal,
// one CG per load case warm-started from the previous call's displacements.
#pragma once
#include <memory>
#include <vector>

#include "topopt/q4_element.h"
#include "topopt/topopt.h"

namespace fab::topopt {

struct MgcgParams {
    double rel_tol = 1e-8;         // ||f - K u|| / ||f|| at which CG stops
    int max_iter = 500;            // CG iterations per load case before giving up (singular K)
    int smooth = 1;                // Jacobi sweeps before and after the coarse correction
    double omega = 0.8;            // Jacobi damping
    int min_coarse_elements = 16;  // stop coarsening below this many cells per level
};

// Number of grid levels MGCG would use for a nelx x nely grid (1: no coarsening possible).
int mgcg_levels(int nelx, int nely, const MgcgParams& params = {});

class MgcgSolver {
  public:
    MgcgSolver(const Problem& p, const ElementMatrix& ke, const MgcgParams& params = {});
    ~MgcgSolver();
    MgcgSolver(const MgcgSolver&) = delete;
    MgcgSolver& operator=(const MgcgSolver&) = delete;

    // Same contract as FemSolver::solve: u[t] full-length, zero at fixed dofs; throws InputError
    // when K is singular (coarse factorisation fails) or CG does not converge (FemSolver then
    // falls back to CHOLMOD).
    void solve(const std::vector<double>& modulus, std::vector<std::vector<double>>& u);

    int levels() const;
    int last_cg_iterations() const { return last_iterations_; }  // summed over load cases

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
    int last_iterations_ = 0;
};

}  // namespace fab::topopt
