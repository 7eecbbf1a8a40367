#include "topopt/fem_assembly.h"

#include <cholmod.h>
#include <omp.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "topopt/mgcg.h"

namespace fab::topopt {

std::array<int, 8> element_dofs(const Problem& p, int e) {
    int i = e % p.nelx, j = e / p.nelx;
    int n[4] = {p.node(i, j), p.node(i + 1, j), p.node(i + 1, j + 1), p.node(i, j + 1)};
    return {2 * n[0], 2 * n[0] + 1, 2 * n[1], 2 * n[1] + 1,
            2 * n[2], 2 * n[2] + 1, 2 * n[3], 2 * n[3] + 1};
}

namespace {

// The 36 local (a <= b) pairs of an 8x8 symmetric element matrix.
struct LocalPairs {
    int a[36], b[36];
    LocalPairs() {
        int k = 0;
        for (int r = 0; r < 8; ++r)
            for (int c = r; c < 8; ++c) a[k] = r, b[k++] = c;
    }
};
const LocalPairs kPairs;
constexpr double kMaxResidual = 1e-6;
// Solver::Auto takes MGCG from this size (measured faster from 60x20 up, docs/readme/topopt.md;
// the direct solve is kept where both take milliseconds).
constexpr int kMgcgAutoElements = 5000;

}  // namespace

struct FemSolver::Impl {
    int n = 0;
    // Lower triangle of K (free dofs) in compressed columns, sorted rows.
    std::vector<int> colptr, rows;
    std::vector<double> values;
    std::vector<int> scatter;  // per element 36 positions into values, -1 when a dof is fixed
    Solver solver = Solver::Cholmod;

    cholmod_common common{};
    cholmod_sparse* A = nullptr;
    cholmod_factor* L = nullptr;
    cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;

    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
    bool eigen_analysed = false;

    ~Impl() {
        if (solver != Solver::Cholmod) return;
        cholmod_free_dense(&B, &common);
        cholmod_free_dense(&X, &common);
        cholmod_free_dense(&Y, &common);
        cholmod_free_dense(&E, &common);
        cholmod_free_factor(&L, &common);
        cholmod_free_sparse(&A, &common);
        cholmod_finish(&common);
    }
    Eigen::Map<const Eigen::SparseMatrix<double>> eigen_matrix() const {
        return {n, n, long(values.size()), colptr.data(), rows.data(), values.data()};
    }
};

static cholmod_sparse* make_cholmod_pattern(FemSolver::Impl& m) {
    cholmod_sparse* A =
        cholmod_allocate_sparse(m.n, m.n, m.rows.size(), 1, 1, -1, CHOLMOD_REAL, &m.common);
    if (!A) throw std::runtime_error("CHOLMOD: out of memory");
    std::copy(m.colptr.begin(), m.colptr.end(), static_cast<int*>(A->p));
    std::copy(m.rows.begin(), m.rows.end(), static_cast<int*>(A->i));
    return A;
}

Solver resolve_solver(const Problem& p, Solver requested) {
    if (requested == Solver::Auto)
        return p.elements() >= kMgcgAutoElements && mgcg_levels(p.nelx, p.nely) >= 2
                   ? Solver::Mgcg
                   : Solver::Cholmod;
    if (requested == Solver::Mgcg && mgcg_levels(p.nelx, p.nely) < 2) return Solver::Cholmod;
    return requested;
}

FemSolver::FemSolver(const Problem& p, Solver requested)
    : problem_(p), ke_(q4_stiffness(p.nu)), impl_(std::make_unique<Impl>()) {
    const Solver solver = resolve_solver(p, requested);
    impl_->solver = solver;
    if (solver == Solver::Mgcg) {
        mgcg_ = std::make_unique<MgcgSolver>(p, ke_);
        return;
    }
    const int ndof = p.dofs();
    free_index_.assign(ndof, 0);
    for (int d : p.fixed_dofs) free_index_[d] = -1;
    for (int d = 0; d < ndof; ++d)
        if (free_index_[d] == 0) {
            free_index_[d] = int(free_.size());
            free_.push_back(d);
        } else {
            free_index_[d] = -1;
        }
    Impl& m = *impl_;
    m.n = int(free_.size());

    build_pattern();
    if (solver != Solver::Cholmod) return;

    // CHOLMOD runs a 4-thread OpenMP team for every supernode; on small 2D supernodes the team
    // start/stop (futex system calls) costs more than it saves, so its regions run on one thread.
    omp_set_max_active_levels(0);
    cholmod_start(&m.common);
    m.common.print = 0;  // errors become InputError, not stderr noise
    // Fill-reducing ordering (CHOLMOD's choice of AMD / METIS, postordered) on the natural
    // numbering, then the free dofs renumbered in that order and analysed again with the natural
    // ordering: cholmod_factorize then works on our lower triangle directly, without the two
    // permuted transposes it would otherwise make at every iteration.
    {
        cholmod_sparse* A0 = make_cholmod_pattern(m);
        m.common.nmethods = 1;
        m.common.method[0].ordering = CHOLMOD_NESDIS;  // best fill on 2D grids (vs AMD, METIS)
        cholmod_factor* L0 = cholmod_analyze(A0, &m.common);
        if (!L0) throw std::runtime_error("CHOLMOD ordering failed");
        const int* perm = static_cast<const int*>(L0->Perm);
        std::vector<int> reordered(m.n);
        for (int q = 0; q < m.n; ++q) reordered[q] = free_[perm[q]];
        cholmod_free_factor(&L0, &m.common);
        cholmod_free_sparse(&A0, &m.common);
        free_ = reordered;
        for (int q = 0; q < m.n; ++q) free_index_[free_[q]] = q;
    }
    build_pattern();
    m.A = make_cholmod_pattern(m);
    m.common.nmethods = 1;
    m.common.method[0].ordering = CHOLMOD_NATURAL;
    m.common.postorder = 0;
    m.common.supernodal = CHOLMOD_SUPERNODAL;
    // Coarser supernodes than CHOLMOD's default (4, 16, 48 / 0.8, 0.1, 0.05): fewer, larger BLAS
    // calls; measured ~15 % faster at 300x100.
    m.common.nrelax[0] = 8, m.common.nrelax[1] = 32, m.common.nrelax[2] = 64;
    m.common.zrelax[0] = 0.8, m.common.zrelax[1] = 0.3, m.common.zrelax[2] = 0.1;
    m.L = cholmod_analyze(m.A, &m.common);  // symbolic factorisation, once
    if (!m.L) throw std::runtime_error("CHOLMOD symbolic analysis failed");
}

// Lower triangle of K over the free dofs (in the current numbering) and the scatter map from
// element matrix entries to its values.
void FemSolver::build_pattern() {
    Impl& m = *impl_;
    const Problem& p = problem_;
    const int ne = p.elements();
    std::vector<std::vector<int>> cols(m.n);
    for (auto& c : cols) c.reserve(18);
    for (int e = 0; e < ne; ++e) {
        auto dofs = element_dofs(p, e);
        for (int k = 0; k < 36; ++k) {
            int fa = free_index_[dofs[kPairs.a[k]]], fb = free_index_[dofs[kPairs.b[k]]];
            if (fa < 0 || fb < 0) continue;
            cols[std::min(fa, fb)].push_back(std::max(fa, fb));
        }
    }
    m.colptr.assign(m.n + 1, 0);
    for (int c = 0; c < m.n; ++c) {
        auto& v = cols[c];
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        m.colptr[c + 1] = m.colptr[c] + int(v.size());
    }
    m.rows.resize(m.colptr[m.n]);
    for (int c = 0; c < m.n; ++c)
        std::copy(cols[c].begin(), cols[c].end(), m.rows.begin() + m.colptr[c]);
    cols = {};
    m.values.assign(m.rows.size(), 0.0);

    m.scatter.assign(size_t(ne) * 36, -1);
    for (int e = 0; e < ne; ++e) {
        auto dofs = element_dofs(p, e);
        for (int k = 0; k < 36; ++k) {
            int fa = free_index_[dofs[kPairs.a[k]]], fb = free_index_[dofs[kPairs.b[k]]];
            if (fa < 0 || fb < 0) continue;
            int c = std::min(fa, fb), r = std::max(fa, fb);
            auto first = m.rows.begin() + m.colptr[c], last = m.rows.begin() + m.colptr[c + 1];
            m.scatter[size_t(e) * 36 + k] = int(std::lower_bound(first, last, r) - m.rows.begin());
        }
    }
}

FemSolver::~FemSolver() = default;

// ||K u - f|| / ||f|| over the free dofs, K symmetric stored as its lower triangle. A singular K
// (a part that can move freely) may still factorise with round-off pivots; then u is garbage and
// this residual is large.
static double relative_residual(const FemSolver::Impl& m, const double* u, const double* f) {
    std::vector<double> r(f, f + m.n);
    for (int c = 0; c < m.n; ++c)
        for (int k = m.colptr[c]; k < m.colptr[c + 1]; ++k) {
            int row = m.rows[k];
            r[row] -= m.values[k] * u[c];
            if (row != c) r[c] -= m.values[k] * u[row];
        }
    double rr = 0, ff = 0;
    for (int k = 0; k < m.n; ++k) rr += r[k] * r[k], ff += f[k] * f[k];
    return ff > 0 ? std::sqrt(rr / ff) : std::sqrt(rr);
}

long FemSolver::nonzeros() const {
    return long(impl_->rows.size());
}

double FemSolver::factor_nonzeros() const {
    const Impl& m = *impl_;
    if (m.solver == Solver::Cholmod) return m.common.lnz;
    return m.eigen_analysed ? double(m.ldlt.matrixL().nestedExpression().nonZeros()) : 0.0;
}

void FemSolver::solve(const std::vector<double>& modulus, std::vector<std::vector<double>>& u) {
    if (mgcg_) {
        try {
            mgcg_->solve(modulus, u);
            return;
        } catch (const InputError&) {
            mgcg_.reset();
            fallback_ = std::make_unique<FemSolver>(problem_, Solver::Cholmod);
        }
    }
    if (fallback_) {
        fallback_->solve(modulus, u);
        return;
    }
    Impl& m = *impl_;
    const Problem& p = problem_;
    const int ne = p.elements(), nt = int(p.loads.size());
    std::fill(m.values.begin(), m.values.end(), 0.0);
    for (int e = 0; e < ne; ++e) {
        const double s = modulus[e] * p.thickness;
        const int* pos = &m.scatter[size_t(e) * 36];
        for (int k = 0; k < 36; ++k)
            if (pos[k] >= 0) m.values[pos[k]] += s * ke_[kPairs.a[k] * 8 + kPairs.b[k]];
    }
    const InputError singular("",
                              "the stiffness matrix is singular (the structure can move freely: "
                              "add supports, or Emin > 0)");
    u.assign(nt, std::vector<double>(p.dofs(), 0.0));
    if (m.solver == Solver::Cholmod) {
        std::copy(m.values.begin(), m.values.end(), static_cast<double*>(m.A->x));
        cholmod_factorize(m.A, m.L, &m.common);
        if (m.common.status == CHOLMOD_NOT_POSDEF || m.L->minor < m.L->n) throw singular;
        if (m.common.status < 0) throw std::runtime_error("CHOLMOD factorisation failed");
        if (!m.B || int(m.B->ncol) != nt) {
            cholmod_free_dense(&m.B, &m.common);
            m.B = cholmod_allocate_dense(m.n, nt, m.n, CHOLMOD_REAL, &m.common);
        }
        double* b = static_cast<double*>(m.B->x);
        for (int t = 0; t < nt; ++t)
            for (int k = 0; k < m.n; ++k) b[size_t(t) * m.n + k] = p.loads[t][free_[k]];
        if (!cholmod_solve2(CHOLMOD_A, m.L, m.B, nullptr, &m.X, nullptr, &m.Y, &m.E, &m.common))
            throw std::runtime_error("CHOLMOD solve failed");
        const double* x = static_cast<const double*>(m.X->x);
        for (int t = 0; t < nt; ++t) {
            if (!(relative_residual(m, x + size_t(t) * m.n, b + size_t(t) * m.n) < kMaxResidual))
                throw singular;
            for (int k = 0; k < m.n; ++k) u[t][free_[k]] = x[size_t(t) * m.n + k];
        }
        return;
    }
    auto K = m.eigen_matrix();
    if (!m.eigen_analysed) {
        m.ldlt.analyzePattern(K);
        m.eigen_analysed = true;
    }
    m.ldlt.factorize(K);
    if (m.ldlt.info() != Eigen::Success || m.ldlt.vectorD().minCoeff() <= 0) throw singular;
    Eigen::VectorXd b(m.n);
    for (int t = 0; t < nt; ++t) {
        for (int k = 0; k < m.n; ++k) b[k] = p.loads[t][free_[k]];
        Eigen::VectorXd x = m.ldlt.solve(b);
        if (!(relative_residual(m, x.data(), b.data()) < kMaxResidual)) throw singular;
        for (int k = 0; k < m.n; ++k) u[t][free_[k]] = x[k];
    }
}

}  // namespace fab::topopt
