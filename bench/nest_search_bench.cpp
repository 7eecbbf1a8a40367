// The strip search of `nest` at fixed work, for comparing its settings independently of the
// machine's load: one chain from the raster docking (a docking budget, so the start repeats),
// first separation, then shrink_strip on a budget of moved copies. Prints each shorter length
// with the moves spent, then the final density and the CPU time.
// Usage: nest_search_bench INSTANCE.json MOVES SEED [key=value ...]
//   keys: global local descents strikes patience reach candidates (separator),
//         explore_share explore_max explore_min compress_max compress_min pool_spread
//         large_share fresh stall burst floor disrupted_moves (strip search), dockings (raster
//         start, default 1000)
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>

#include "core/progress.h"
#include "furniture/nest.h"
#include "furniture/random.h"
#include "furniture/separator.h"
#include "furniture/strip_model.h"
#include "furniture/strip_search.h"

using namespace fab;
using namespace fab::furniture;

namespace {

double cpu_now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

bool apply(const std::string& key, double v, StripSearchParams& p, long& dockings) {
    SeparatorParams& s = p.separator;
    const std::map<std::string, double*> reals{
        {"explore_share", &p.explore_share}, {"explore_max", &p.explore_max},
        {"explore_min", &p.explore_min},     {"compress_max", &p.compress_max},
        {"compress_min", &p.compress_min},   {"pool_spread", &p.pool_spread},
        {"large_share", &p.large_share},     {"fresh", &p.explore_fresh},
        {"stall", &p.explore_stall},         {"burst", &p.stall_compress},
        {"floor", &p.stall_floor},           {"reach", &s.reach}};
    const std::map<std::string, int*> ints{
        {"global", &s.global_samples}, {"local", &s.local_samples},
        {"descents", &s.descents},     {"strikes", &s.strikes},
        {"patience", &s.patience},     {"candidates", &s.line_candidates},
        {"workers", &s.workers}};
    if (auto r = reals.find(key); r != reals.end()) return *r->second = v, true;
    if (auto i = ints.find(key); i != ints.end()) return *i->second = int(v), true;
    if (key == "dockings") return dockings = long(v), true;
    if (key == "disrupted_moves") return p.disrupted_moves = long(v), true;
    if (key == "carry") return p.carry_covered = v != 0, true;
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: nest_search_bench INSTANCE.json MOVES SEED [key=value ...]\n");
        return 2;
    }
    const NestInstance inst = read_nest_instance(argv[1]);
    const long moves = std::atol(argv[2]);
    const std::uint64_t seed = std::strtoull(argv[3], nullptr, 10);
    StripSearchParams sp;
    long dockings = 1000;
    for (int a = 4; a < argc; ++a) {
        const std::string arg = argv[a];
        const size_t eq = arg.find('=');
        if (eq == std::string::npos ||
            !apply(arg.substr(0, eq), std::atof(arg.c_str() + eq + 1), sp, dockings)) {
            std::fprintf(stderr, "nest_search_bench: unknown setting %s\n", arg.c_str());
            return 2;
        }
    }
    NestParams np;
    np.max_dockings = dockings;
    np.max_moves = 0;
    np.chains = 1;
    np.seed = seed;
    const NestResult raster = nest(inst, np);
    const StripModel model = build_strip_model(inst);
    StripState s;
    if (!state_from_result(model, inst, raster, s)) return 1;
    const double area = inst.item_area() * model.scale / inst.strip_height;
    const double cpu0 = cpu_now();
    const Stopwatch clock;
    SearchBudget budget{&clock, 1e300, moves, 0};
    Rng rng(derive_seed(seed, 1000));
    Separator first(model, sp.separator);
    std::int64_t length = used_length(model, s);
    bool separated = false;
    for (int k = 0; k < 6 && !separated && !budget.over(); ++k, length += length / 25)
        separated = first.separate(s, length, rng, budget);
    if (!separated) return 1;
    std::printf("raster %.2f %%, separated at %.2f %% after %ld moves\n", 100 * raster.density,
                100 * area / double(used_length(model, s)), budget.moves);
    StripSearchStats stats;
    const StripState best = shrink_strip(
        model, s, sp, rng, budget,
        [&](std::int64_t l) {
            std::printf("  %9ld moves %7.1f s  %.3f %%\n", budget.moves, cpu_now() - cpu0,
                        100 * area / double(l));
        },
        &stats);
    const char* origins[] = {"explore from best", "explore disrupted", "compression"};
    for (int o = 0; o < StripSearchStats::origins; ++o)
        std::printf("%s: %ld tries, %ld shorter, %ld moves\n", origins[o], stats.tries[o],
                    stats.successes[o], stats.moves[o]);
    const NestResult r = result_from_state(model, inst, best);
    std::printf("final %.3f %% seed %llu moves %ld cpu %.1f s valid %d\n", 100 * r.density,
                (unsigned long long)seed, budget.moves, cpu_now() - cpu0,
                int(validate_nest(inst, r).ok()));
    return 0;
}
