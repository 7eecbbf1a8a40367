// The long sweep of tests/mechanism/generated_scenes_test.cpp: N seeded scenes spread over every
// family of mechanism/scene_generator.h, each through the whole pipeline, checked as printable
// (0 collisions, watertight, chassis in one piece, axles held). Prints the pass count per family,
// the failures and where the time went.
//   build/mechanism_sweep_bench [N=2000] [first seed=1000] [family]
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include "../tests/mechanism/mechanism_properties.h"
#include "mechanism/scene_generator.h"

using namespace fab;
using namespace fab::mechanism;

int main(int argc, char** argv) {
    const int n = argc > 1 ? std::atoi(argv[1]) : 2000;
    const std::uint64_t first = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1000;
    std::vector<std::string> families = generator_families();
    if (argc > 3) families = {argv[3]};
    std::mutex mutex;
    std::map<std::string, std::pair<int, int>> tally;  // family → passed, run
    std::map<std::string, double> seconds;
    std::vector<std::string> failures;
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(0, n, [&](int k) {
        const std::string& family = families[static_cast<size_t>(k) % families.size()];
        const std::uint64_t seed = first + static_cast<std::uint64_t>(k) / families.size();
        const std::string what = family + " seed " + std::to_string(seed);
        std::string problem;
        Json stage_seconds;
        try {
            Scene scene = parse_scene_json(generate_scene(family, seed).dump(), what);
            PipelineResult r = run_pipeline(scene, fast_pipeline_params(), what);
            problem = printable_problem(r);
            stage_seconds = r.seconds;
        } catch (const std::exception& e) {
            problem = std::string("error: ") + e.what();
        }
        std::lock_guard<std::mutex> lock(mutex);
        auto& t = tally[family];
        ++t.second;
        t.first += problem.empty();
        if (!problem.empty()) failures.push_back(what + ": " + problem);
        if (stage_seconds.is_object())
            for (auto it = stage_seconds.begin(); it != stage_seconds.end(); ++it)
                seconds[it.key()] += it.value().get<double>();
    });
    int passed = 0;
    for (const std::string& f : failures) std::printf("FAIL %s\n", f.substr(0, 300).c_str());
    for (const auto& [family, t] : tally) {
        std::printf("%-14s %4d / %4d\n", family.c_str(), t.first, t.second);
        passed += t.first;
    }
    std::printf("stage seconds (summed over scenes):");
    for (const auto& [stage, s] : seconds) std::printf(" %s %.1f", stage.c_str(), s);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("\n%d / %d scenes printable, %.1f s wall\n", passed, n, wall);
    return passed == n ? 0 : 1;
}
