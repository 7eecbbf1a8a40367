// Many load cases against one stiffness matrix, reduced exactly to a few (thesis 2.1.4.2: the
// chassis carries the background-joint reactions of all T frames, E = Σ_t f_t·u_t, K u_t = f_t).
//
// With F = [f_1 … f_T], Σ_t f_tᵀK⁻¹f_t = trace(K⁻¹ F Fᵀ), and every element's sensitivity
// Σ_t u_tᵀK_e u_t = trace(K_e K⁻¹ F Fᵀ K⁻¹) also depends on F only through F Fᵀ. F is zero outside
// the few loaded degrees of freedom, so F Fᵀ is a small m × m matrix there; its eigenvectors
// scaled by √λ give r ≤ min(T, m) vectors G with G Gᵀ = F Fᵀ. Optimising with G as the load cases
// is then the same problem as with all T cases, for any densities — one factorisation of K per
// iteration and r right-hand sides instead of T.
#pragma once
#include <vector>

namespace fab::topopt {

// Load cases given on a common list of degrees of freedom: cases[t][k] is the force of case t on
// dof dofs[k] (other dofs unloaded).
struct SparseLoads {
    std::vector<int> dofs;
    std::vector<std::vector<double>> cases;
};

struct LoadReduction {
    SparseLoads reduced;     // r cases on the same dofs, G Gᵀ = F Fᵀ up to the dropped part
    int original_cases = 0;  // T
    double dropped_fraction = 0;  // Σ of the dropped eigenvalues / trace(F Fᵀ) (rank cut-off)
};

// Eigenvalues below rel_tol · λ_max are dropped (they are rounding noise of a rank-deficient F).
LoadReduction reduce_load_cases(const SparseLoads& loads, double rel_tol = 1e-12);

// Dense load vectors (Problem::loads layout, `dofs` entries each) from sparse cases.
std::vector<std::vector<double>> dense_loads(const SparseLoads& loads, int dofs);

}  // namespace fab::topopt
