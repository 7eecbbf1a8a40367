// Finite-element analysis on the regular grid (Solver::Mgcg delegates to mgcg.h): the sparse
// pattern of K over the free degrees of freedom is built once, with its symbolic factorisation
// (CHOLMOD, or Eigen's SimplicialLDLT); each call then only scatters the element moduli into the
// values, refactorises numerically and solves every load case against the one factor. CHOLMOD and
// Eigen stay inside the .cpp.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "topopt/q4_element.h"
#include "topopt/topopt.h"

namespace fab::topopt {

// Global dofs of element e in the local order of q4_stiffness.
std::array<int, 8> element_dofs(const Problem& p, int e);

class MgcgSolver;

class FemSolver {
  public:
    // Throws InputError when the problem is malformed (see validate()).
    FemSolver(const Problem& p, Solver solver);
    ~FemSolver();
    FemSolver(const FemSolver&) = delete;
    FemSolver& operator=(const FemSolver&) = delete;

    // K = sum_e modulus[e] * thickness * KE; solves K u_t = f_t for every load case. `u` gets one
    // full-length displacement vector per case (zero at fixed dofs). Throws InputError when K is
    // singular (not positive definite).
    void solve(const std::vector<double>& modulus, std::vector<std::vector<double>>& u);

    const ElementMatrix& ke() const { return ke_; }
    int free_dofs() const { return int(free_.size()); }
    long nonzeros() const;           // stored nonzeros of the lower triangle of K
    double factor_nonzeros() const;  // of the last factor (0 before the first solve)

    struct Impl;  // solver state (CHOLMOD or Eigen), defined in the .cpp

  private:
    void build_pattern();
    const Problem& problem_;
    ElementMatrix ke_;
    std::vector<int> free_;        // free index -> global dof
    std::vector<int> free_index_;  // global dof -> free index or -1
    std::unique_ptr<Impl> impl_;
    std::unique_ptr<MgcgSolver> mgcg_;  // when the resolved solver is Solver::Mgcg
    // MGCG that does not converge (a singular or extremely ill-conditioned K, e.g. a part held
    // only by Emin material) hands over to CHOLMOD for this and every later solve.
    std::unique_ptr<FemSolver> fallback_;
};

}  // namespace fab::topopt
