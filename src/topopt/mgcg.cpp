#include "topopt/mgcg.h"

#include <cholmod.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/error.h"

namespace fab::topopt {

namespace {

using Mat8 = std::array<double, 64>;

// One grid of the hierarchy: nx x ny cells, (nx + 1)(ny + 1) nodes numbered row-major as on the
// fine grid. Vectors are kept zero at fixed dofs, so the operator there is the identity.
struct Level {
    int nx = 0, ny = 0;
    std::vector<char> fixed;       // per dof
    std::vector<double> cells;     // 64 per cell (levels >= 1), rows/columns of fixed dofs zero
    std::vector<float> cells_f;    // the same in single precision, for apply (bandwidth)
    std::vector<char> dirty;       // per cell: touches a fine fixed dof (built explicitly)
    std::vector<double> inv_diag;  // Jacobi, 0 at fixed dofs
    std::vector<double> x, b, r;   // V-cycle work vectors
    int dofs() const { return 2 * (nx + 1) * (ny + 1); }
    int cell_count() const { return nx * ny; }
    // Dofs of cell (i, j) in the local order of q4_stiffness (LL, LR, UR, UL corners).
    std::array<int, 8> cell_dofs(int i, int j) const {
        int n0 = j * (nx + 1) + i, n1 = n0 + 1, n2 = n0 + nx + 2, n3 = n0 + nx + 1;
        return {2 * n0, 2 * n0 + 1, 2 * n1, 2 * n1 + 1, 2 * n2, 2 * n2 + 1, 2 * n3, 2 * n3 + 1};
    }
};

// Bilinear prolongation from a coarse cell's corners to the corners of its fine child in
// quadrant (qa, qb): P[fine local dof][coarse local dof].
Mat8 child_prolongation(int qa, int qb) {
    const int cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
    auto w = [](int half, int corner) { return corner == 0 ? (2 - half) / 2.0 : half / 2.0; };
    Mat8 P{};
    for (int k = 0; k < 4; ++k)
        for (int m = 0; m < 4; ++m) {
            double s = w(qa + cx[k], cx[m]) * w(qb + cy[k], cy[m]);
            P[(2 * k) * 8 + 2 * m] = s;
            P[(2 * k + 1) * 8 + 2 * m + 1] = s;
        }
    return P;
}

// out += scale * P^T K P.
void add_galerkin(const Mat8& P, const double* K, double scale, double* out) {
    double KP[64];
    for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 8; ++c) {
            double s = 0;
            for (int k = 0; k < 8; ++k) s += K[r * 8 + k] * P[k * 8 + c];
            KP[r * 8 + c] = s;
        }
    for (int r = 0; r < 8; ++r)
        for (int c = 0; c < 8; ++c) {
            double s = 0;
            for (int k = 0; k < 8; ++k) s += P[k * 8 + r] * KP[k * 8 + c];
            out[r * 8 + c] += scale * s;
        }
}

void mask(const std::array<int, 8>& dofs, const std::vector<char>& fixed, double* K) {
    for (int a = 0; a < 8; ++a)
        if (fixed[dofs[a]])
            for (int b = 0; b < 8; ++b) K[a * 8 + b] = K[b * 8 + a] = 0.0;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
    return s;
}

}  // namespace

int mgcg_levels(int nelx, int nely, const MgcgParams& params) {
    int levels = 1;
    while (nelx % 2 == 0 && nely % 2 == 0 &&
           (nelx / 2) * (nely / 2) >= params.min_coarse_elements) {
        nelx /= 2, nely /= 2;
        ++levels;
    }
    return levels;
}

struct MgcgSolver::Impl {
    const Problem& p;
    ElementMatrix ke;
    MgcgParams params;
    std::vector<Level> lev;
    std::vector<std::vector<Mat8>> table;  // table[l][a + b 2^l]: fine element (a, b) of a cell
    std::array<Mat8, 4> child_P;
    std::vector<double> scale;              // E_e * thickness of the fine elements
    std::vector<std::vector<double>> warm;  // previous displacements per load case
    std::vector<int> fixed0;                // fixed fine dofs
    std::vector<double> f, r, z, d, q;      // CG vectors

    // Coarsest level: lower triangle in compressed columns, CHOLMOD factor.
    std::vector<int> colptr, rows, scatter, diag_pos;
    cholmod_common common{};
    cholmod_sparse* A = nullptr;
    cholmod_factor* L = nullptr;
    cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;

    Impl(const Problem& problem, const ElementMatrix& k, const MgcgParams& prm)
        : p(problem), ke(k), params(prm) {}
    ~Impl() {
        cholmod_free_dense(&B, &common);
        cholmod_free_dense(&X, &common);
        cholmod_free_dense(&Y, &common);
        cholmod_free_dense(&E, &common);
        cholmod_free_factor(&L, &common);
        cholmod_free_sparse(&A, &common);
        cholmod_finish(&common);
    }

    void setup();
    void build_coarse_pattern();
    void update(const std::vector<double>& modulus);
    void apply(int l, const std::vector<double>& x, std::vector<double>& y) const;
    void restrict_to(int l, const std::vector<double>& fine, std::vector<double>& coarse) const;
    void prolong_add(int l, const std::vector<double>& coarse, std::vector<double>& fine) const;
    void smooth(int l, int sweeps);
    void vcycle(int l);
    void coarse_solve();
    int pcg(const std::vector<double>& f, std::vector<double>& u);
};

void MgcgSolver::Impl::setup() {
    const int levels = mgcg_levels(p.nelx, p.nely, params);
    if (levels < 2) throw std::logic_error("MGCG needs a grid that can be coarsened");
    lev.resize(levels);
    for (int l = 0; l < levels; ++l) {
        Level& L = lev[l];
        L.nx = p.nelx >> l, L.ny = p.nely >> l;
        L.fixed.assign(L.dofs(), 0);
        L.x.assign(L.dofs(), 0.0), L.b = L.x, L.r = L.x;
        L.inv_diag = L.x;
        if (l > 0) {
            L.cells.assign(size_t(L.cell_count()) * 64, 0.0);
            L.dirty.assign(L.cell_count(), 0);
        }
    }
    for (int d : p.fixed_dofs) lev[0].fixed[d] = 1;
    for (int d = 0; d < lev[0].dofs(); ++d)
        if (lev[0].fixed[d]) fixed0.push_back(d);
    // A coarse dof is fixed when the fine dof at the same place is (injection).
    for (int l = 1; l < levels; ++l) {
        const Level& F = lev[l - 1];
        Level& C = lev[l];
        for (int j = 0; j <= C.ny; ++j)
            for (int i = 0; i <= C.nx; ++i)
                for (int d = 0; d < 2; ++d)
                    C.fixed[2 * (j * (C.nx + 1) + i) + d] =
                        F.fixed[2 * (2 * j * (F.nx + 1) + 2 * i) + d];
    }
    // Cells whose closure holds a fine fixed dof get their Galerkin matrix explicitly; the others
    // are a linear combination of precomputed matrices (table) weighted by the fine moduli.
    std::vector<char> fine_dirty(p.elements(), 0);
    for (int j = 0; j < p.nely; ++j)
        for (int i = 0; i < p.nelx; ++i)
            for (int d : lev[0].cell_dofs(i, j))
                if (lev[0].fixed[d]) fine_dirty[j * p.nelx + i] = 1;
    for (int l = 1; l < levels; ++l) {
        Level& C = lev[l];
        const int fnx = lev[l - 1].nx;
        const std::vector<char>& below = l == 1 ? fine_dirty : lev[l - 1].dirty;
        for (int j = 0; j < C.ny; ++j)
            for (int i = 0; i < C.nx; ++i)
                for (int q = 0; q < 4; ++q)
                    if (below[(2 * j + q / 2) * fnx + 2 * i + q % 2]) C.dirty[j * C.nx + i] = 1;
    }
    for (int q = 0; q < 4; ++q) child_P[q] = child_prolongation(q % 2, q / 2);
    table.resize(levels);
    table[0] = {Mat8{}};
    std::copy(ke.begin(), ke.end(), table[0][0].begin());
    for (int l = 1; l < levels; ++l) {
        const int side = 1 << l, half = side / 2;
        table[l].assign(size_t(side) * side, Mat8{});
        for (int b = 0; b < side; ++b)
            for (int a = 0; a < side; ++a) {
                const int q = (a / half) + 2 * (b / half);
                add_galerkin(child_P[q], table[l - 1][(a % half) + (b % half) * half].data(), 1.0,
                             table[l][a + b * side].data());
            }
    }
    build_coarse_pattern();
}

void MgcgSolver::Impl::build_coarse_pattern() {
    const Level& C = lev.back();
    const int n = C.dofs();
    std::vector<std::vector<int>> cols(n);
    for (int j = 0; j < C.ny; ++j)
        for (int i = 0; i < C.nx; ++i) {
            auto d = C.cell_dofs(i, j);
            for (int a = 0; a < 8; ++a)
                for (int b = 0; b < 8; ++b)
                    if (d[a] >= d[b]) cols[d[b]].push_back(d[a]);
        }
    colptr.assign(n + 1, 0);
    for (int c = 0; c < n; ++c) {
        auto& v = cols[c];
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        colptr[c + 1] = colptr[c] + int(v.size());
    }
    rows.resize(colptr[n]);
    for (int c = 0; c < n; ++c) std::copy(cols[c].begin(), cols[c].end(), rows.begin() + colptr[c]);
    auto position = [&](int r, int c) {
        auto first = rows.begin() + colptr[c], last = rows.begin() + colptr[c + 1];
        return int(std::lower_bound(first, last, r) - rows.begin());
    };
    scatter.assign(size_t(C.cell_count()) * 64, -1);
    for (int j = 0; j < C.ny; ++j)
        for (int i = 0; i < C.nx; ++i) {
            auto d = C.cell_dofs(i, j);
            for (int a = 0; a < 8; ++a)
                for (int b = 0; b < 8; ++b)
                    if (d[a] >= d[b])
                        scatter[size_t(j * C.nx + i) * 64 + a * 8 + b] = position(d[a], d[b]);
        }
    diag_pos.clear();
    for (int c = 0; c < n; ++c)
        if (C.fixed[c]) diag_pos.push_back(position(c, c));

    omp_set_max_active_levels(0);  // as in fem_assembly.cpp: CHOLMOD's OpenMP teams cost more here
    cholmod_start(&common);
    common.print = 0;
    A = cholmod_allocate_sparse(n, n, rows.size(), 1, 1, -1, CHOLMOD_REAL, &common);
    if (!A) throw std::runtime_error("CHOLMOD: out of memory");
    std::copy(colptr.begin(), colptr.end(), static_cast<int*>(A->p));
    std::copy(rows.begin(), rows.end(), static_cast<int*>(A->i));
    L = cholmod_analyze(A, &common);
    if (!L) throw std::runtime_error("CHOLMOD symbolic analysis failed");
    B = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &common);
}

// Galerkin matrices of every coarse cell, Jacobi diagonals, and the coarsest factorisation.
void MgcgSolver::Impl::update(const std::vector<double>& modulus) {
    const int ne = p.elements();
    scale.resize(ne);
    for (int e = 0; e < ne; ++e) scale[e] = modulus[e] * p.thickness;
    for (size_t l = 1; l < lev.size(); ++l) {
        Level& C = lev[l];
        std::fill(C.cells.begin(), C.cells.end(), 0.0);
        const int side = 1 << l;
        for (int j = 0; j < p.nely; ++j)
            for (int i = 0; i < p.nelx; ++i) {
                const int c = (j >> l) * C.nx + (i >> l);
                if (C.dirty[c]) continue;
                const double s = scale[j * p.nelx + i];
                const double* M = table[l][(i & (side - 1)) + (j & (side - 1)) * side].data();
                double* K = &C.cells[size_t(c) * 64];
                for (int k = 0; k < 64; ++k) K[k] += s * M[k];
            }
        const Level& F = lev[l - 1];
        for (int j = 0; j < C.ny; ++j)
            for (int i = 0; i < C.nx; ++i) {
                const int c = j * C.nx + i;
                if (!C.dirty[c]) continue;
                double* K = &C.cells[size_t(c) * 64];
                for (int q = 0; q < 4; ++q) {
                    const int fi = 2 * i + q % 2, fj = 2 * j + q / 2;
                    Mat8 child;
                    if (l == 1) {
                        const double s = scale[fj * p.nelx + fi];
                        for (int k = 0; k < 64; ++k) child[k] = s * ke[k];
                    } else {
                        std::copy_n(&F.cells[size_t(fj * F.nx + fi) * 64], 64, child.begin());
                    }
                    mask(F.cell_dofs(fi, fj), F.fixed, child.data());
                    add_galerkin(child_P[q], child.data(), 1.0, K);
                }
                mask(C.cell_dofs(i, j), C.fixed, K);
            }
    }
    for (size_t l = 1; l + 1 < lev.size(); ++l)
        lev[l].cells_f.assign(lev[l].cells.begin(), lev[l].cells.end());
    for (size_t l = 0; l + 1 < lev.size(); ++l) {
        Level& Lv = lev[l];
        std::vector<double>& d = Lv.inv_diag;
        std::fill(d.begin(), d.end(), 0.0);
        for (int j = 0; j < Lv.ny; ++j)
            for (int i = 0; i < Lv.nx; ++i) {
                auto dofs = Lv.cell_dofs(i, j);
                for (int a = 0; a < 8; ++a)
                    d[dofs[a]] += l == 0 ? scale[j * Lv.nx + i] * ke[a * 9]
                                         : Lv.cells[size_t(j * Lv.nx + i) * 64 + a * 9];
            }
        for (size_t k = 0; k < d.size(); ++k)
            d[k] = Lv.fixed[k] || !(d[k] > 0) ? 0.0 : params.omega / d[k];
    }
    const Level& C = lev.back();
    double* v = static_cast<double*>(A->x);
    std::fill(v, v + rows.size(), 0.0);
    for (size_t k = 0; k < scatter.size(); ++k)
        if (scatter[k] >= 0) v[scatter[k]] += C.cells[k];
    for (int pos : diag_pos) v[pos] = 1.0;
    cholmod_factorize(A, L, &common);
    if (common.status == CHOLMOD_NOT_POSDEF || L->minor < L->n)
        throw InputError("",
                         "the stiffness matrix is singular (the structure can move freely: add "
                         "supports, or Emin > 0)");
    if (common.status < 0) throw std::runtime_error("CHOLMOD factorisation failed");
}

namespace {

// y += s K xe scattered to the cell's dofs: lo, lo + 1, lo + 2, lo + 3 (lower nodes), hi + 2,
// hi + 3, hi, hi + 1 (upper right, upper left).
template <class T>
inline void cell_product(const T* K, double s, const double* __restrict x, double* __restrict y,
                         int lo, int hi) {
    const double xe[8] = {x[lo],     x[lo + 1], x[lo + 2], x[lo + 3],
                          x[hi + 2], x[hi + 3], x[hi],     x[hi + 1]};
    double ye[8];
    for (int a = 0; a < 8; ++a) {
        double v = 0;
        for (int b = 0; b < 8; ++b) v += double(K[a * 8 + b]) * xe[b];
        ye[a] = s * v;
    }
    y[lo] += ye[0], y[lo + 1] += ye[1], y[lo + 2] += ye[2], y[lo + 3] += ye[3];
    y[hi + 2] += ye[4], y[hi + 3] += ye[5], y[hi] += ye[6], y[hi + 1] += ye[7];
}

}  // namespace

// y = A_l x (x zero at fixed dofs; y is then zero there too): the fine level matrix-free
// (E_e KE), coarse levels from their single-precision cell matrices. Compiled twice (AVX2/FMA
// and baseline x86-64; the loader picks one): this is the solver's hot spot.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("arch=haswell", "default")))
#endif
void MgcgSolver::Impl::apply(int l, const std::vector<double>& xv, std::vector<double>& yv) const {
    const Level& Lv = lev[l];
    const double* __restrict x = xv.data();
    double* __restrict y = yv.data();
    std::fill(yv.begin(), yv.end(), 0.0);
    const int nx = Lv.nx, row = 2 * (nx + 1);
    if (l == 0) {
        double K0[64];
        std::copy(ke.begin(), ke.end(), K0);
        for (int j = 0; j < Lv.ny; ++j)
            for (int i = 0; i < nx; ++i)
                cell_product(K0, scale[j * nx + i], x, y, j * row + 2 * i, (j + 1) * row + 2 * i);
        for (int d : fixed0) y[d] = 0.0;
        return;
    }
    const float* K = Lv.cells_f.data();
    for (int j = 0; j < Lv.ny; ++j)
        for (int i = 0; i < nx; ++i)
            cell_product(K + size_t(j * nx + i) * 64, 1.0, x, y, j * row + 2 * i,
                         (j + 1) * row + 2 * i);
}

// coarse = P^T fine (bilinear weights over the node grids), zero at coarse fixed dofs.
void MgcgSolver::Impl::restrict_to(int l, const std::vector<double>& fine,
                                   std::vector<double>& coarse) const {
    const Level &F = lev[l], &C = lev[l + 1];
    std::fill(coarse.begin(), coarse.end(), 0.0);
    for (int j = 0; j <= F.ny; ++j)
        for (int i = 0; i <= F.nx; ++i) {
            const int I = i / 2, J = j / 2, ox = i % 2, oy = j % 2;
            const double wx = ox ? 0.5 : 1.0, wy = oy ? 0.5 : 1.0;
            const double* f = &fine[2 * (j * (F.nx + 1) + i)];
            for (int b = 0; b <= oy; ++b)
                for (int a = 0; a <= ox; ++a) {
                    double* c = &coarse[2 * ((J + b) * (C.nx + 1) + I + a)];
                    c[0] += wx * wy * f[0];
                    c[1] += wx * wy * f[1];
                }
        }
    for (size_t k = 0; k < coarse.size(); ++k)
        if (C.fixed[k]) coarse[k] = 0.0;
}

// fine += P coarse, zero at fine fixed dofs.
void MgcgSolver::Impl::prolong_add(int l, const std::vector<double>& coarse,
                                   std::vector<double>& fine) const {
    const Level &F = lev[l], &C = lev[l + 1];
    for (int j = 0; j <= F.ny; ++j)
        for (int i = 0; i <= F.nx; ++i) {
            const int I = i / 2, J = j / 2, ox = i % 2, oy = j % 2;
            const int k = 2 * (j * (F.nx + 1) + i);
            if (F.fixed[k] && F.fixed[k + 1]) continue;
            const double wx = ox ? 0.5 : 1.0, wy = oy ? 0.5 : 1.0;
            double vx = 0, vy = 0;
            for (int b = 0; b <= oy; ++b)
                for (int a = 0; a <= ox; ++a) {
                    const double* c = &coarse[2 * ((J + b) * (C.nx + 1) + I + a)];
                    vx += wx * wy * c[0];
                    vy += wx * wy * c[1];
                }
            if (!F.fixed[k]) fine[k] += vx;
            if (!F.fixed[k + 1]) fine[k + 1] += vy;
        }
}

// Damped Jacobi sweeps x += omega D^-1 (b - A x).
void MgcgSolver::Impl::smooth(int l, int sweeps) {
    Level& Lv = lev[l];
    for (int s = 0; s < sweeps; ++s) {
        apply(l, Lv.x, Lv.r);
        for (size_t k = 0; k < Lv.x.size(); ++k) Lv.x[k] += Lv.inv_diag[k] * (Lv.b[k] - Lv.r[k]);
    }
}

void MgcgSolver::Impl::coarse_solve() {
    Level& C = lev.back();
    std::copy(C.b.begin(), C.b.end(), static_cast<double*>(B->x));
    if (!cholmod_solve2(CHOLMOD_A, L, B, nullptr, &X, nullptr, &Y, &E, &common))
        throw std::runtime_error("CHOLMOD solve failed");
    const double* x = static_cast<const double*>(X->x);
    std::copy(x, x + C.x.size(), C.x.begin());
}

// Symmetric V-cycle from x = 0: lev[l].x ~ A_l^-1 lev[l].b.
void MgcgSolver::Impl::vcycle(int l) {
    if (l + 1 == int(lev.size())) {
        coarse_solve();
        return;
    }
    Level& Lv = lev[l];
    for (size_t k = 0; k < Lv.x.size(); ++k) Lv.x[k] = Lv.inv_diag[k] * Lv.b[k];
    smooth(l, params.smooth - 1);
    apply(l, Lv.x, Lv.r);
    for (size_t k = 0; k < Lv.r.size(); ++k) Lv.r[k] = Lv.b[k] - Lv.r[k];
    restrict_to(l, Lv.r, lev[l + 1].b);
    vcycle(l + 1);
    prolong_add(l, lev[l + 1].x, Lv.x);
    smooth(l, params.smooth);
}

// Preconditioned CG for A_0 u = f from the given u; returns the iteration count.
int MgcgSolver::Impl::pcg(const std::vector<double>& f_full, std::vector<double>& u) {
    Level& F = lev[0];
    const size_t n = F.x.size();
    f = f_full;
    r.resize(n), z.resize(n), d.resize(n), q.resize(n);
    for (size_t k = 0; k < n; ++k)
        if (F.fixed[k]) f[k] = 0.0, u[k] = 0.0;
    const double fnorm = std::sqrt(dot(f, f));
    if (fnorm == 0) {
        std::fill(u.begin(), u.end(), 0.0);
        return 0;
    }
    auto true_residual = [&] {
        apply(0, u, q);
        for (size_t k = 0; k < n; ++k) r[k] = f[k] - q[k];
        return std::sqrt(dot(r, r));
    };
    true_residual();
    double rz = 0;
    bool restart = true;
    // The recursive residual can drift from f - K u (badly so when K is singular and u grows
    // without bound): at convergence it is checked against the true one, and CG restarted from
    // the true residual when they disagree; a few failed restarts mean K is singular.
    for (int it = 0, restarts = 0; it < params.max_iter && restarts <= 2; ++it) {
        if (std::sqrt(dot(r, r)) <= params.rel_tol * fnorm) {
            if (true_residual() <= 10 * params.rel_tol * fnorm) return it;
            restart = true;
            ++restarts;
        }
        F.b = r;
        vcycle(0);
        z.swap(F.x);
        F.x.assign(n, 0.0);
        const double rz_new = dot(r, z);
        if (restart)
            d = z;
        else
            for (size_t k = 0; k < n; ++k) d[k] = z[k] + (rz_new / rz) * d[k];
        restart = false;
        rz = rz_new;
        apply(0, d, q);
        const double dq = dot(d, q);
        if (!(dq > 0)) break;
        const double alpha = rz / dq;
        for (size_t k = 0; k < n; ++k) u[k] += alpha * d[k], r[k] -= alpha * q[k];
    }
    throw InputError("",
                     "the stiffness matrix is singular or too ill-conditioned for MGCG (use "
                     "--solver cholmod, add supports, or Emin > 0)");
}

MgcgSolver::MgcgSolver(const Problem& p, const ElementMatrix& ke, const MgcgParams& params)
    : impl_(std::make_unique<Impl>(p, ke, params)) {
    impl_->setup();
}

MgcgSolver::~MgcgSolver() = default;

int MgcgSolver::levels() const {
    return int(impl_->lev.size());
}

void MgcgSolver::solve(const std::vector<double>& modulus, std::vector<std::vector<double>>& u) {
    Impl& m = *impl_;
    const int nt = int(m.p.loads.size());
    m.update(modulus);
    m.warm.resize(nt, std::vector<double>(m.p.dofs(), 0.0));
    last_iterations_ = 0;
    for (int t = 0; t < nt; ++t) last_iterations_ += m.pcg(m.p.loads[t], m.warm[t]);
    u = m.warm;
}

}  // namespace fab::topopt
