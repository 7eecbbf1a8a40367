// Row helpers of the pathway scan of the navigation graph (thesis 1.4.4: go-around pathways at a
// distance from the print, medial pathways between print paths), on the nearest-site transform:
// a row's squared distances, and a quick test, four cells at a time, of which cells of a row can
// get a pathway node at all (most cells of the grid cannot: far from the print's ring distance
// and with the same nearest site as their right and upper neighbours).
#pragma once
#include <algorithm>
#include <cstdint>
#include <limits>

#include "slicer/cleancolor/feature_transform.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fab::cleancolor {

constexpr std::int32_t kNoSiteDistance = std::numeric_limits<std::int32_t>::max();

// out[i] = squared distance of cell (i, j) to its nearest site row[i], kNoSiteDistance for none.
inline void site_distances_row(const SiteXY* row, int j, int w, std::int32_t* out) {
    for (int i = 0; i < w; ++i) {
        const std::int32_t di = i - row[i].x, dj = j - row[i].y;
        out[i] = row[i].x < 0 ? kNoSiteDistance : di * di + dj * dj;
    }
}

// Calls f(i), in increasing i, for every cell i of row j that may get a pathway node: a cell
// at distance d with d >= r2 and a 4-neighbour nearer than r2 (go-around), or a right or upper
// neighbour q at distance dq with d and dq >= m2 and a nearest site farther than
// max(16, min(d, dq)) squared pixels from the cell's (medial); f decides the rest.
// dp, dc, dn: squared distances of rows j - 1, j, j + 1 (kNoSiteDistance where there is no
// row), each readable at -1 and w (kNoSiteDistance there); row, up: nearest sites of rows j and
// j + 1 (up null on the last row).
template <class F>
void for_each_pathway_cell(const std::int32_t* dp, const std::int32_t* dc, const std::int32_t* dn,
                           const SiteXY* row, const SiteXY* up, int w, std::int32_t r2,
                           std::int32_t m2, F&& f) {
    int i = 0;
#if defined(__SSE2__)
    const __m128i vr2 = _mm_set1_epi32(r2), vm2 = _mm_set1_epi32(m2),
                  none = _mm_set1_epi32(kNoSiteDistance), v16 = _mm_set1_epi32(16);
    auto ld = [](const void* p) { return _mm_loadu_si128(static_cast<const __m128i*>(p)); };
    for (; i + 4 <= w - 1; i += 4) {  // the right neighbour of all four is in the row
        const __m128i d = ld(dc + i);
        const __m128i far = _mm_cmpeq_epi32(d, none);
        const __m128i near_any = _mm_or_si128(
            _mm_or_si128(_mm_cmplt_epi32(ld(dc + i - 1), vr2),
                         _mm_cmplt_epi32(ld(dc + i + 1), vr2)),
            _mm_or_si128(_mm_cmplt_epi32(ld(dp + i), vr2), _mm_cmplt_epi32(ld(dn + i), vr2)));
        // go-around: !(d < r2) && !far && near_any
        const __m128i go = _mm_andnot_si128(_mm_or_si128(_mm_cmplt_epi32(d, vr2), far), near_any);
        // medial, towards the right (dir 0) or upper (dir 1) neighbour with distance dq and
        // site q: !(d < m2) && !far, q a site, !(min(d, dq) < m2), |s - q|^2 > max(16, min(d, dq))
        const __m128i s = ld(row + i);
        const __m128i not_near =
            _mm_andnot_si128(_mm_or_si128(_mm_cmplt_epi32(d, vm2), far), _mm_set1_epi32(-1));
        auto medial_to = [&](__m128i q, __m128i dq) {
            const __m128i lt = _mm_cmplt_epi32(dq, d);
            const __m128i dm = _mm_or_si128(_mm_and_si128(lt, dq), _mm_andnot_si128(lt, d));
            const __m128i diff = _mm_sub_epi16(s, q), sep = _mm_madd_epi16(diff, diff);
            const __m128i big = _mm_cmpgt_epi32(dm, v16);
            const __m128i lim = _mm_or_si128(_mm_and_si128(big, dm), _mm_andnot_si128(big, v16));
            const __m128i ok =
                _mm_andnot_si128(_mm_or_si128(_mm_cmpeq_epi32(dq, none), _mm_cmplt_epi32(dm, vm2)),
                                 _mm_cmpgt_epi32(sep, lim));
            return _mm_and_si128(ok, not_near);
        };
        __m128i medial = medial_to(ld(row + i + 1), ld(dc + i + 1));
        if (up) medial = _mm_or_si128(medial, medial_to(ld(up + i), ld(dn + i)));
        const int mask = _mm_movemask_ps(_mm_castsi128_ps(_mm_or_si128(go, medial)));
        if (mask == 0) continue;
        for (int k = 0; k < 4; ++k)
            if (mask >> k & 1) f(i + k);
    }
#endif
    // The same tests one cell at a time (the row's last cells; every cell without SSE2).
    auto medial_to = [&](std::int32_t d, SiteXY s, SiteXY q, std::int32_t dq) {
        if (dq == kNoSiteDistance) return false;
        const std::int32_t dm = std::min(d, dq), sx = s.x - q.x, sy = s.y - q.y;
        return dm >= m2 && sx * sx + sy * sy > std::max<std::int32_t>(16, dm);
    };
    for (; i < w; ++i) {
        const std::int32_t d = dc[i];
        if (d == kNoSiteDistance) continue;
        const bool go = d >= r2 && (dc[i - 1] < r2 || dc[i + 1] < r2 || dp[i] < r2 || dn[i] < r2);
        const bool medial =
            d >= m2 && ((i + 1 < w && medial_to(d, row[i], row[i + 1], dc[i + 1])) ||
                        (up && medial_to(d, row[i], up[i], dn[i])));
        if (go || medial) f(i);
    }
}

}  // namespace fab::cleancolor
