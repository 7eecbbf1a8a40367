// 2D SIMP topology optimisation for minimum compliance (thesis: state of the art 4.1.3, chassis
// synthesis 2.1.4), faithful to Andreassen et al. 2011, "Efficient topology optimization in
// MATLAB using 88 lines of code" (top88): bilinear Q4 plane-stress elements on a regular grid,
// modified SIMP E = Emin + rho^p (E0 - Emin), sensitivity or density filter with cone weights,
// optimality-criteria update, several load cases against one factorisation of K per iteration.
//
// This header is the module's stable public interface (used by the mechanism chassis).
//
// Grid convention (y up, millimetres): element (i, j) with i in [0, nelx) from the left and
// j in [0, nely) from the bottom covers [origin + (i, j) h, origin + (i+1, j+1) h]; its index is
// j * nelx + i (row-major, the layout of fab::FloatGrid). Node (i, j), i in [0, nelx],
// j in [0, nely], sits at origin + (i, j) h, index j * (nelx + 1) + i; its degrees of freedom are
// 2 * node (x, positive right) and 2 * node + 1 (y, positive up).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/bitmap.h"
#include "core/polygon.h"
#include "core/vec.h"

namespace fab::topopt {

enum class Filter { None, Sensitivity, Density };

// Per-element passive state.
enum class Passive : std::uint8_t { Free = 0, Void = 1, Solid = 2 };

struct Problem {
    int nelx = 60, nely = 20;
    double h = 1.0;          // element size, mm
    Vec2 origin{};           // mm position of node (0, 0)
    double E0 = 1.0;         // Young's modulus of solid material (any consistent unit)
    double Emin = 1e-9;      // modulus of void (modified SIMP)
    double nu = 0.3;         // Poisson's ratio
    double thickness = 1.0;  // plane-stress thickness (scales K; top88 uses 1)
    double penal = 3.0;
    double volfrac = 0.5;  // target volume fraction in (0, 1]
    double rmin = 1.5;     // filter radius, in elements
    Filter filter = Filter::Sensitivity;
    std::vector<Passive> passive;  // empty, or nelx * nely entries
    std::vector<int> fixed_dofs;   // indices of fixed degrees of freedom (duplicates allowed)
    // Load cases: each a vector of 2 * (nelx + 1) * (nely + 1) nodal forces. The objective is the
    // sum of the cases' compliances f_t . u_t.
    std::vector<std::vector<double>> loads;
    double tol = 0.01;  // stop when the max density change is below tol
    int max_iter = 1000;
    // Optional continuation on the volume target: when non-empty, the optimiser runs to
    // convergence for each target in turn, warm-started from the previous one (e.g. the thesis's
    // chassis: 10 % then reduced); `volfrac` is then ignored. Result::stages records each.
    std::vector<double> volfrac_schedule;

    int nodes() const { return (nelx + 1) * (nely + 1); }
    int dofs() const { return 2 * nodes(); }
    int elements() const { return nelx * nely; }
    int node(int i, int j) const { return j * (nelx + 1) + i; }
    int element(int i, int j) const { return j * nelx + i; }
    Vec2 node_position(int i, int j) const { return {origin.x + i * h, origin.y + j * h}; }
};

// Cholmod: sparse Cholesky refactorised every iteration (exact). EigenLDLT: Eigen's simplicial
// LDLT (fallback). Mgcg: multigrid-preconditioned CG (Amir, Aage & Lazarov 2014; mgcg.h), for
// grids that halve at least once; iterative to a relative residual of 1e-9. Auto: Mgcg where
// measured faster (large grids that coarsen), else Cholmod.
enum class Solver { Cholmod, EigenLDLT, Mgcg, Auto };

struct Options {
    Solver solver = Solver::Cholmod;
};

// The solver `Auto` resolves to for this grid (others are returned unchanged; Mgcg falls back
// to Cholmod on a grid that cannot be coarsened).
Solver resolve_solver(const Problem& p, Solver requested);

// What the progress callback sees after each iteration (numbers as top88 prints them).
struct Iteration {
    int iteration = 0;      // 1-based
    double compliance = 0;  // objective at the densities used for this iteration's analysis
    double volume = 0;      // mean physical density after the update
    double change = 0;      // max |x_new - x|
    int stage = 0;          // index into volfrac_schedule (0 without a schedule)
    // The physical densities after this iteration (layout of Result::densities); valid only
    // during the callback. Lets a caller show the design converging.
    const std::vector<double>* densities = nullptr;
};
// Return false to stop early (the result then holds the last completed iteration).
using ProgressCallback = std::function<bool(const Iteration&)>;

struct Stage {
    double volfrac = 0;
    int iterations = 0;
    double compliance = 0;
    std::vector<double> densities;  // physical densities at the end of the stage
};

struct Result {
    std::vector<double> densities;           // physical densities (filtered when Filter::Density)
    std::vector<double> compliance_history;  // one per iteration
    std::vector<double> change_history;
    std::vector<double> case_compliance;  // per load case, at the last analysis
    double compliance = 0;                // last entry of compliance_history (top88's final "Obj")
    double volume_fraction = 0;           // mean of densities
    int iterations = 0;                   // total over stages
    bool converged = false;     // change < tol (last stage) rather than max_iter / callback
    std::vector<Stage> stages;  // one per volfrac_schedule entry (one entry without schedule)
    double setup_seconds = 0;   // element matrix, pattern, symbolic analysis, filter
    double seconds = 0;         // total wall time
};

// Checks the problem (sizes, volfrac in (0, 1], supports that remove rigid-body motion, loads
// inside the domain) and runs SIMP. Throws fab::InputError for a bad or singular problem.
Result optimize(const Problem& problem, const Options& options = {},
                const ProgressCallback& progress = {});

// Throws fab::InputError with a clear message when the problem cannot be solved.
void validate(const Problem& problem);

// Compliance of each load case for given physical densities (no optimisation).
std::vector<double> evaluate_compliance(const Problem& problem,
                                        const std::vector<double>& densities,
                                        const Options& options = {});

// ---- building problems from millimetre geometry -------------------------------------------

// The MBB half-beam of top88: unit elements, E0 = 1, Emin = 1e-9, nu = 0.3, x fixed on the left
// edge, y fixed at the bottom-right node, unit downward load at the top-left node.
Problem mbb_problem(int nelx, int nely, double volfrac, double penal, double rmin, Filter filter);

// A chassis domain with the thesis's settings (2.1.4.2): 2 mm elements, ABS (E = 2300 MPa,
// nu = 0.35), Emin = 1e-9 E, penalty 3, density filter rmin 1.5 elements, target 10 % of the
// area; the grid covers [origin, origin + size] (rounded up to whole elements). Supports, loads
// (one case per recorded time frame) and passive regions are added by the caller.
Problem chassis_problem(Vec2 origin, Vec2 size, double element_mm = 2.0);

// Nearest node to a point (clamped to the grid), as (i, j).
std::pair<int, int> nearest_node(const Problem& p, Vec2 point);
bool inside_domain(const Problem& p, Vec2 point, double slack_mm = 1e-9);
// Nodes within a closed region (on or inside), or within `radius` mm of a segment.
std::vector<int> nodes_in_region(const Problem& p, const Paths& region);
std::vector<int> nodes_near_segment(const Problem& p, Vec2 a, Vec2 b, double radius);
void fix_nodes(Problem& p, const std::vector<int>& nodes, bool fix_x, bool fix_y);
// Adds force `f` (split evenly over `nodes`) to load case `load_case` (grown as needed).
void add_force(Problem& p, int load_case, const std::vector<int>& nodes, Vec2 f);
// Marks every element whose centre is inside `region` with `state`.
void set_passive(Problem& p, const Paths& region, Passive state);

// ---- post-processing for fabrication (thesis 2.1.4.2) --------------------------------------

// Densities as a grid over the domain (pixel = h, origin = problem origin).
FloatGrid density_grid(const Problem& p, const std::vector<double>& densities);

struct OutlineParams {
    bool smooth = true;  // 3x3 box filter first
    float iso = 0.25f;   // contour isovalue
};
// Closed outline (mm, outers CCW, holes CW) of the material: smoothing then marching squares.
Paths outline(const Problem& p, const std::vector<double>& densities,
              const OutlineParams& params = {});

struct Connectivity {
    bool connected = false;    // every point lies in one solid component
    int components = 0;        // solid components in the (smoothed, thresholded) field
    std::vector<int> missing;  // indices of points not in the main component
};
// Is every point (supports, load points, mm) on one connected solid component of the field
// (smoothed and thresholded as `params`, 8-connected)?
Connectivity check_connectivity(const Problem& p, const std::vector<double>& densities,
                                const std::vector<Vec2>& points, const OutlineParams& params = {});

// The same for groups of points (e.g. every node of one support edge): a group is connected when
// any of its points touches the main component; `missing` then holds group indices.
Connectivity check_group_connectivity(const Problem& p, const std::vector<double>& densities,
                                      const std::vector<std::vector<Vec2>>& groups,
                                      const OutlineParams& params = {});

// Thesis 2.1.4.2 (chassis): optimise for each volume target of `schedule` in turn (decreasing,
// warm-started) and keep the last stage before the first one whose structure no longer joins
// every anchor group. `volfrac` is the chosen target (0 when even the first stage
// is disconnected, then `result` holds that first stage).
struct VolumeSearch {
    double volfrac = 0;
    bool connected = false;
    Result result;  // densities/compliance of the chosen stage; stages = all stages run
};
VolumeSearch smallest_connected_volume(const Problem& p, const std::vector<double>& schedule,
                                       const std::vector<std::vector<Vec2>>& anchor_groups,
                                       const Options& options = {},
                                       const OutlineParams& params = {});

// Points of the problem's supports and loads (node positions of fixed dofs and nonzero forces).
std::vector<Vec2> support_and_load_points(const Problem& p);

// ---- pictures and drawings ------------------------------------------------------------------

// Density picture (white 0 .. black 1), `scale` pixels per element, y up in the picture.
Image density_image(const Problem& p, const std::vector<double>& densities, int scale = 4);
// SVG (mm, cut red fill:none) and DXF R12 (mm, POLYLINE on layer "cut", domain on "domain").
std::string outline_svg(const Problem& p, const Paths& outline);
std::string outline_dxf(const Problem& p, const Paths& outline);

}  // namespace fab::topopt
