// `fabsynth shelf SPEC.json -o OUTDIR [--variations N] [--seed S] [--report FILE]`:
// a shelf synthesised from the boxes it must hold (thesis chapter 3).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "cli/commands.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/progress.h"
#include "shelf/export.h"
#include "shelf/spec.h"
#include "shelf/synthesis.h"

namespace fab::cli {
namespace {

const char* kUsage =
    "usage: fabsynth shelf SPEC.json -o OUTDIR [--variations N] [--seed S] [--report FILE.json]\n"
    "Synthesises a shelf of wooden planks holding every item of SPEC.json and keeping clear of "
    "its\n"
    "avoid zones (thesis ch. 3, Algorithm 10). SPEC.json: {\"items\": [{\"name\", \"min\": "
    "[x,y,z],\n"
    "\"max\": [x,y,z], \"mass_kg\"?}], \"avoid\": [...], \"plank\": {\"thickness\": 18, \"width\": "
    "250},\n"
    "\"stock\": {\"length\": 2400, \"kerf\": 3}, \"room\"?: {\"min\", \"max\"}} in mm, z up, floor "
    "at z = 0.\n"
    "Writes OUTDIR/shelf.json (editable with `fabsynth shelf-edit`), shelf.obj, shelf.3mf, "
    "views.png,\n"
    "cutlist.csv, cutlist.svg and report.json.\n"
    "  -o, --output DIR    output folder (required)\n"
    "  --variations N      also draw N random variations (OUTDIR/variations/NN/), favouring less "
    "wood\n"
    "  --seed S            seed of the variations (default 1; same seed, same bytes)\n"
    "  --report FILE       also write the figures to FILE\n";

long parse_long(const std::string& opt, const std::string& v, long lo, long hi) {
    char* end = nullptr;
    long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || x < lo || x > hi)
        throw InputError("", opt + " expects an integer in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "]");
    return x;
}

}  // namespace

int run_shelf(const Args& args) {
    std::string spec_path, out, report_path;
    long variations = 0;
    unsigned long long seed = 1;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) throw InputError("", a + " needs a value");
            return args[++i];
        };
        if (a == "--help" || a == "-h") {
            std::printf("%s", kUsage);
            return 0;
        } else if (a == "-o" || a == "--output") {
            out = value();
        } else if (a == "--variations") {
            variations = parse_long(a, value(), 0, 1000);
        } else if (a == "--seed") {
            seed = (unsigned long long)parse_long(a, value(), 0, 0x7fffffffffffffffL);
        } else if (a == "--report") {
            report_path = value();
        } else if (!a.empty() && a[0] == '-') {
            throw InputError("", "unknown option '" + a + "' (see fabsynth shelf --help)");
        } else if (spec_path.empty()) {
            spec_path = a;
        } else {
            throw InputError("", "more than one SPEC.json given");
        }
    }
    if (spec_path.empty() || out.empty()) {
        std::fprintf(stderr, "%s", kUsage);
        return 2;
    }
    Stopwatch total;
    shelf::Spec spec = shelf::read_spec(spec_path);
    Stopwatch sw;
    shelf::Shelf result, naive;
    try {
        bool fallback = false;
        result = shelf::synthesize_robust(spec, {}, 30, &fallback);
        if (fallback)
            std::fprintf(stderr,
                         "fabsynth: note: the greedy synthesis got stuck; kept the best of 30 "
                         "random variations\n");
        naive = shelf::naive_shelf(spec);
    } catch (const InputError& e) {
        throw InputError(e.file().empty() ? spec_path : e.file(), e.what());
    }
    double t_synth = sw.seconds();
    sw.reset();
    std::vector<std::string> warnings;
    Json report = shelf::write_shelf_outputs(out, result, warnings);
    report["naive"] = {{"planks", naive.planks.size()},
                       {"wood_length_mm", std::round(shelf::wood_length(naive) * 10) / 10}};
    report["seconds"]["synthesis"] = t_synth;
    report["seconds"]["export"] = sw.seconds();
    if (variations > 0) {
        std::mt19937_64 rng(seed);
        Json vars = Json::array();
        Progress bar("variations", variations);
        for (long k = 1; k <= variations; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "/variations/%02ld", k);
            shelf::Shelf v;
            try {
                v = shelf::synthesize_variation(spec, rng);
            } catch (const InputError& e) {
                warnings.push_back("variation " + std::to_string(k) + " failed: " + e.what());
                continue;
            }
            std::vector<std::string> w;
            Json f = shelf::write_shelf_outputs(out + name, v, w);
            f["name"] = std::string(name + 1);
            vars.push_back(f);
            bar.advance();
        }
        report["variations"] = vars;
        report["seed"] = seed;
    }
    report["seconds"]["total"] = total.seconds();
    for (const std::string& w : warnings)
        std::fprintf(stderr, "fabsynth: warning: %s\n", w.c_str());
    if (!report["stable"].get<bool>())
        std::fprintf(stderr, "fabsynth: warning: the shelf is not stable (margin %.1f mm)\n",
                     report["margin_mm"].get<double>());
    write_json_file(out + "/report.json", report);
    if (!report_path.empty()) write_json_file(report_path, report);
    std::printf(
        "shelf: %d planks, %.0f mm of wood (naive %d planks, %.0f mm), %d stock planks, %s, margin "
        "%.0f mm -> %s\n",
        report["planks"].get<int>(), report["wood_length_mm"].get<double>(),
        report["naive"]["planks"].get<int>(), report["naive"]["wood_length_mm"].get<double>(),
        report["stock_planks"].get<int>(), report["stable"].get<bool>() ? "stable" : "NOT stable",
        report["margin_mm"].get<double>(), out.c_str());
    return 0;
}

}  // namespace fab::cli
