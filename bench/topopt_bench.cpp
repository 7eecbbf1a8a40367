// Time per SIMP iteration of the MBB half-beam (density filter, rmin scaled with the mesh as in
// top88's 300x100 / rmin 4 case) from 60x20 to 600x200, plus the once-only setup stages.
//   build/bench/topopt_bench --benchmark_counters_tabular=true
// BM_Iteration/nelx:N/solver:S (S = 0 CHOLMOD, 2 MGCG): "Time" is wall time per optimisation
// iteration (setup excluded), cpu_per_it_s the process CPU time per iteration (the machine may
// be shared: CPU time is the steadier figure).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>

#include "topopt/fem_assembly.h"
#include "topopt/filters.h"
#include "topopt/topopt.h"

using namespace fab::topopt;

namespace {

Problem mbb(int nelx) {
    const int nely = nelx / 3;
    return mbb_problem(nelx, nely, 0.5, 3.0, std::max(1.5, 4.0 * nelx / 300.0), Filter::Density);
}

double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Runs of 1 and 1 + kIters iterations; their difference is kIters iterations without setup.
void BM_Iteration(benchmark::State& state) {
    constexpr int kIters = 5;
    Problem p = mbb(int(state.range(0)));
    const Options options{Solver(state.range(1))};
    double setup = 0, cpu_per_it = 0;
    for (auto _ : state) {
        p.max_iter = 1;
        double c0 = process_cpu_seconds();
        Result one = optimize(p, options);
        double c1 = process_cpu_seconds();
        p.max_iter = 1 + kIters;
        Result more = optimize(p, options);
        double c2 = process_cpu_seconds();
        state.SetIterationTime((more.seconds - one.seconds) / kIters);
        cpu_per_it = ((c2 - c1) - (c1 - c0)) / kIters;
        setup = more.setup_seconds;
    }
    state.counters["elements"] = p.elements();
    state.counters["cpu_per_it_s"] = cpu_per_it;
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

// Second argument: the solver (0 CHOLMOD, 2 MGCG).
BENCHMARK(BM_Iteration)
    ->ArgsProduct({{60, 150, 300, 450, 600}, {int(Solver::Cholmod), int(Solver::Mgcg)}})
    ->ArgNames({"nelx", "solver"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK(BM_Solve)->Arg(60)->Arg(150)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);

// One MGCG solve from a cold start (no warm start: the first iteration's cost), uniform 0.125.
void BM_MgcgSolve(benchmark::State& state) {
    Problem p = mbb(int(state.range(0)));
    std::vector<double> modulus(p.elements(), 0.125);
    std::vector<std::vector<double>> u;
    for (auto _ : state) {
        FemSolver fem(p, Solver::Mgcg);
        fem.solve(modulus, u);
    }
}
BENCHMARK(BM_MgcgSolve)->Arg(60)->Arg(150)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Setup)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterBuild)->Arg(300)->Arg(600)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
