// Time per SIMP iteration of the MBB half-beam (density filter, rmin scaled with the mesh as in
// top88's 300x100 / rmin 4 case) from 60x20 to 600x200, plus the once-only setup stages.
//   build/bench/topopt_bench --benchmark_counters_tabular=true
// "Time" is wall time per optimisation iteration (setup excluded), "CPU" the process CPU time.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "topopt/fem_assembly.h"
#include "topopt/filters.h"
#include "topopt/topopt.h"

using namespace fab::topopt;

namespace {

Problem mbb(int nelx) {
    const int nely = nelx / 3;
    return mbb_problem(nelx, nely, 0.5, 3.0, std::max(1.5, 4.0 * nelx / 300.0), Filter::Density);
}

void BM_Iteration(benchmark::State& state) {
    Problem p = mbb(int(state.range(0)));
    p.max_iter = 5;
    double setup = 0;
    for (auto _ : state) {
        Result r = optimize(p);
        state.SetIterationTime((r.seconds - r.setup_seconds) / r.iterations);
        setup = r.setup_seconds;
    }
    state.counters["elements"] = p.elements();
    state.counters["setup_s"] = setup;
}

void BM_Setup(benchmark::State& state) {  // pattern + ordering + symbolic factorisation
    Problem p = mbb(int(state.range(0)));
    for (auto _ : state) {
        FemSolver fem(p, Solver::Cholmod);
        benchmark::DoNotOptimize(fem.nonzeros());
    }
}

void BM_FilterBuild(benchmark::State& state) {
    Problem p = mbb(int(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(build_filter(p.nelx, p.nely, p.rmin).cols.size());
}

void BM_Solve(benchmark::State& state) {  // one numeric factorisation + solve
    Problem p = mbb(int(state.range(0)));
    FemSolver fem(p, Solver::Cholmod);
    std::vector<double> modulus(p.elements(), 0.125);
    std::vector<std::vector<double>> u;
    for (auto _ : state) fem.solve(modulus, u);
    state.counters["factor_nnz"] = fem.factor_nonzeros();
}

}  // namespace

BENCHMARK(BM_Iteration)->Arg(60)->Arg(150)->Arg(300)->Arg(450)->Arg(600)->UseManualTime()
    ->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Solve)->Arg(60)->Arg(150)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Setup)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterBuild)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
