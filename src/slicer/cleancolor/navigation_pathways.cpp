// Thesis 1.4.4 "Navigation", the pathways from the distance field of the sites: go-around
// pathways at go_around nozzle widths, medial pathways between print paths (both sides of the
// cell edges where the closest sites are far apart), and the rampart channel in every
// extruder's frame.
#include <algorithm>
#include <cmath>

#include "slicer/cleancolor/navigation_build.h"
#include "slicer/cleancolor/pathway_scan.h"
#include "slicer/cleancolor/raster_util.h"

namespace fab::cleancolor {

namespace {

// Distance thresholds of the scan, squared cells: the squared pixel distances are integers,
// compared with the thresholds' ceilings (d >= x exactly when d >= ceil(x)), no conversion per
// cell.
struct ScanThresholds {
    long r2, min_medial2;
};

// The pathway nodes of cell (i, j); dp, dc, dn the squared distances of rows j - 1, j, j + 1.
void pathway_cell(GraphBuild& b, int i, int j, const std::int32_t* dp, const std::int32_t* dc,
                  const std::int32_t* dn, const ScanThresholds& t) {
    const int w = b.w, h = b.h;
    const long r2 = t.r2, min_medial2 = t.min_medial2;
    const std::vector<SiteXY>& near = b.sc.near;
    const int c = b.cell_of(i, j);
    const long d = dc[i] == kNoSiteDistance ? kFarSite : dc[i];
    if (d >= r2 && d < kFarSite) {
        bool edge = (i > 0 && dc[i - 1] < r2) || (i + 1 < w && dc[i + 1] < r2) ||
                    (j > 0 && dp[i] < r2) || (j + 1 < h && dn[i] < r2);
        if (edge) b.bl.add(c, -1, NodeKind::GoAround);
    }
    if (d < min_medial2 || d >= kFarSite) return;
    for (int dir = 0; dir < 2; ++dir) {
        int a = i + (dir == 0), bj = j + (dir == 1);
        if (a >= w || bj >= h) continue;
        const SiteXY s1 = near[c], s2 = near[b.cell_of(a, bj)];
        if (s2.x < 0 || (s1.x == s2.x && s1.y == s2.y)) continue;
        // Gaps narrower than two nozzle widths get no pathway (nothing travels between
        // neighbouring perimeters); sites must see the cell at more than ~60° apart.
        const long d2 = dir == 0 ? dc[a] : dn[i], dm = std::min(d, d2);
        if (dm < min_medial2) continue;
        const long sx = s1.x - s2.x, sy = s1.y - s2.y, sep = sx * sx + sy * sy;
        if (sep > std::max(16L, dm) && !b.open_end(s1.y * w + s1.x) &&
            !b.open_end(s2.y * w + s2.x)) {
            b.bl.add(c, -1, NodeKind::Medial);
            b.bl.add(b.cell_of(a, bj), -1, NodeKind::Medial);
        }
    }
}

// Go-around and medial pathways, row by row.
void scan_pathways(GraphBuild& b) {
    const int w = b.w, h = b.h;
    const std::vector<SiteXY>& near = b.sc.near;
    const double min_medial = std::max(2.0, b.p.nozzle / b.res);
    const ScanThresholds t{long(std::ceil(b.radius_px * b.radius_px)),
                           long(std::ceil(min_medial * min_medial))};
    // The squared distances of rows j - 1, j, j + 1, each computed once (a column of
    // kNoSiteDistance each side; rows outside the grid all kNoSiteDistance).
    std::vector<std::int32_t> row_d[3];
    for (auto& r : row_d) r.assign(size_t(w) + 2, kNoSiteDistance);
    auto fill_row = [&](int j, std::vector<std::int32_t>& r) {
        if (j < 0 || j >= h)
            std::fill(r.begin(), r.end(), kNoSiteDistance);
        else
            site_distances_row(near.data() + size_t(j) * w, j, w, r.data() + 1);
    };
    fill_row(0, row_d[1]);
    fill_row(1, row_d[2]);
    const std::int32_t r2_32 = std::int32_t(std::min<long>(t.r2, kNoSiteDistance)),
                       m2_32 = std::int32_t(std::min<long>(t.min_medial2, kNoSiteDistance));
    for (int j = 0; j < h; ++j) {
        const std::int32_t* dp = row_d[0].data() + 1;  // row j - 1
        const std::int32_t* dc = row_d[1].data() + 1;
        const std::int32_t* dn = row_d[2].data() + 1;  // row j + 1
        const SiteXY* nrow = near.data() + size_t(j) * w;
        // (only the cells that can get a node; the same tests, in the same order)
        for_each_pathway_cell(dp, dc, dn, nrow, j + 1 < h ? nrow + w : nullptr, w, r2_32, m2_32,
                              [&](int i) { pathway_cell(b, i, j, dp, dc, dn, t); });
        std::swap(row_d[0], row_d[1]);
        std::swap(row_d[1], row_d[2]);
        fill_row(j + 2, row_d[2]);
    }
}

// Rampart circulation pathways in every extruder's frame.
void add_rampart_pathways(GraphBuild& b) {
    const GridFrame& f = b.g.frame;
    for (const Path& ring : b.in.channel)
        for (const Vec2& o : b.off)
            for_each_path_pixel(f, translate(Paths{ring}, o * -1.0)[0], true, [&](int a, int c) {
                if (!f.inside(a, c)) return;
                int n = b.bl.add(c * f.width + a, -1, NodeKind::Rampart);
                b.bl.rampart[n] = 1;
            });
}

}  // namespace

void add_pathways(GraphBuild& b) {
    scan_pathways(b);
    add_rampart_pathways(b);
}

}  // namespace fab::cleancolor
