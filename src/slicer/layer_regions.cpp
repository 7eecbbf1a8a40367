#include "slicer/layer_regions.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace fab::slicer {

RegionsResult resolve_regions(const std::vector<VolumeSlices>& volumes, size_t layer_count) {
    RegionsResult out;
    out.layers.resize(layer_count);
    std::vector<double> overlap(layer_count, 0);
    tbb::parallel_for(size_t(0), layer_count, [&](size_t l) {
        std::map<int, Paths> by_extruder;
        // volumes after the current one with a part on this layer, per extruder: with a single
        // extruder no volume clips another, and the scan of the later ones is skipped
        std::map<int, size_t> later_count;
        size_t later_total = 0;
        for (size_t v = volumes.size(); v-- > 0;) {
            const Paths& own = volumes[v].layers[l];
            if (own.empty()) continue;
            Paths kept = own;
            if (later_total > later_count[volumes[v].extruder]) {
                // only volumes of other extruders clip; same-extruder volumes simply unite
                Paths others;
                for (size_t w = v + 1; w < volumes.size(); ++w)
                    if (volumes[w].extruder != volumes[v].extruder)
                        others.insert(others.end(), volumes[w].layers[l].begin(),
                                      volumes[w].layers[l].end());
                if (!others.empty()) {
                    kept = difference(own, others);
                    overlap[l] += std::max(0.0, area(own) - area(kept));
                }
            }
            Paths& acc = by_extruder[volumes[v].extruder];
            acc.insert(acc.end(), kept.begin(), kept.end());
            ++later_count[volumes[v].extruder];
            ++later_total;
        }
        for (auto& [e, paths] : by_extruder) {
            Paths region = normalize(paths);
            if (!region.empty()) out.layers[l].push_back({e, std::move(region)});
        }
    });
    for (double a : overlap) out.overlap_mm2 += a;
    return out;
}

}  // namespace fab::slicer
