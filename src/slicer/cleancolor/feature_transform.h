// Nearest-site transform of a grid: for every cell, (approximately) the closest site cell, by two
// raster passes propagating site coordinates (Danielsson's 8SSEDT). The navigation graph needs the
// site itself, not only the distance (G(d(e)) in thesis 1.4.4).
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fab::cleancolor {

// The nearest site of a cell as grid coordinates; x < 0: no site at all.
struct SiteXY {
    std::int16_t x = -1, y = -1;
};

// is_site(k) says whether cell k (j * width + i) is a site. Fills `near` (resized to the grid,
// reused between calls without reallocation) with every cell's nearest site. Grids up to 32767
// cells a side.
template <class IsSite>
void nearest_sites(int w, int h, IsSite&& is_site, std::vector<SiteXY>& near);

// sites: cell indices (j * width + i). Returns per cell the nearest site's cell index, or -1.
std::vector<int> nearest_site_transform(int width, int height, const std::vector<int>& sites);

template <class IsSite>
void nearest_sites(int w, int h, IsSite&& is_site, std::vector<SiteXY>& near) {
    if (near.size() < std::size_t(w) * h) near.resize(std::size_t(w) * h);
    if (w <= 0 || h <= 0) return;
    // Each row sweep relaxes a cell from its row neighbour after (forward: before) the cell
    // itself and the three cells of the row before: those candidates are computed for the
    // whole row first (four cells at a time), then one sweep along the row carries the
    // neighbour's site with its squared distance updated incrementally. Ties are broken as in
    // the cell-by-cell order (first nearest in relaxation order).
    using D = std::int64_t;
    constexpr std::int32_t kNone32 = std::numeric_limits<std::int32_t>::max();
    constexpr D kBig = D(1) << 60;  // a carried "no site": grows along a sweep, never wins
    struct Buffers {
        std::vector<SiteXY> cand;
        std::vector<std::int32_t> d, t;
        std::vector<D> best;
    } buf{std::vector<SiteXY>(std::size_t(w)), std::vector<std::int32_t>(std::size_t(w)),
          std::vector<std::int32_t>(std::size_t(w)), std::vector<D>(std::size_t(w))};
    SiteXY* cand = buf.cand.data();
    std::int32_t* cd32 = buf.d.data();
    std::int32_t* ct32 = buf.t.data();
    D* bst = buf.best.data();
    auto d2 = [](int i, int j, SiteXY s) -> std::int32_t {
        const std::int32_t di = i - s.x, dj = j - s.y;
        return s.x < 0 ? kNone32 : di * di + dj * dj;
    };
    auto wide = [](std::int32_t d) { return d == kNone32 ? kBig : D(d); };
    auto dx_of = [](int i, SiteXY s) { return s.x < 0 ? D(0) : D(i - s.x); };
#if defined(__SSE2__)
    const __m128i maxv = _mm_set1_epi32(kNone32);
    // Squared distances of cells (x lanes i..i+3, y = j) to four sites, kNone32 for none.
    auto dist4 = [&](__m128i ij, __m128i s) {
        const __m128i v = _mm_sub_epi16(ij, s);
        const __m128i d = _mm_madd_epi16(v, v);
        const __m128i none = _mm_srai_epi32(_mm_slli_epi32(s, 16), 31);
        return _mm_or_si128(_mm_andnot_si128(none, d), _mm_and_si128(none, maxv));
    };
    auto sel = [](__m128i m, __m128i a, __m128i b) {
        return _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b));
    };
    auto load = [](const SiteXY* p) {
        return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    };
    auto ij_of = [](int i, int j) {
        return _mm_add_epi32(_mm_set_epi16(short(j), 3, short(j), 2, short(j), 1, short(j), 0),
                             _mm_set1_epi32(i));
    };
#endif
    for (int j = 0; j < h; ++j) {
        SiteXY* row = near.data() + std::size_t(j) * w;
        const SiteXY* down = j > 0 ? row - w : nullptr;
        // Candidates: the first nearest of down-left, down, down-right.
        auto scalar = [&](int i) {
            SiteXY s{};
            std::int32_t d = kNone32;
            if (down) {
                if (i > 0) {
                    const std::int32_t e = d2(i, j, down[i - 1]);
                    if (e < d) d = e, s = down[i - 1];
                }
                const std::int32_t e = d2(i, j, down[i]);
                if (e < d) d = e, s = down[i];
                if (i + 1 < w) {
                    const std::int32_t e2 = d2(i, j, down[i + 1]);
                    if (e2 < d) d = e2, s = down[i + 1];
                }
            }
            cand[i] = s, cd32[i] = d;
        };
        int i = 0;
#if defined(__SSE2__)
        if (down) {
            scalar(0);
            for (i = 1; i + 4 <= w - 1; i += 4) {
                const __m128i ij = ij_of(i, j);
                __m128i s = load(down + i - 1), d = dist4(ij, s);
                __m128i e = load(down + i), de = dist4(ij, e), b = _mm_cmplt_epi32(de, d);
                s = sel(b, e, s), d = sel(b, de, d);
                e = load(down + i + 1), de = dist4(ij, e), b = _mm_cmplt_epi32(de, d);
                s = sel(b, e, s), d = sel(b, de, d);
                _mm_storeu_si128(reinterpret_cast<__m128i*>(cand + i), s);
                _mm_storeu_si128(reinterpret_cast<__m128i*>(cd32 + i), d);
            }
        }
#endif
        for (; i < w; ++i) scalar(i);
        for (int k = 0; k < w; ++k)
            if (is_site(std::size_t(j) * w + k))
                cand[k] = {std::int16_t(k), std::int16_t(j)}, cd32[k] = 0;
        // Left to right: the left neighbour (relaxed first) wins ties.
        SiteXY cs = cand[0];
        D cd = wide(cd32[0]), cdx = dx_of(0, cs);
        row[0] = cs, bst[0] = cd;
        for (int k = 1; k < w; ++k) {
            const D dl = cd + 2 * cdx + 1, t = wide(cd32[k]);
            if (dl <= t) {
                cd = dl, ++cdx;
            } else {
                cs = cand[k], cd = t, cdx = dx_of(k, cs);
            }
            row[k] = cs, bst[k] = cd;
        }
        // Right to left: strictly nearer only.
        cs = row[w - 1], cd = bst[w - 1], cdx = dx_of(w - 1, cs);
        for (int k = w - 2; k >= 0; --k) {
            const D dr = cd + 1 - 2 * cdx;
            if (dr < bst[k]) {
                row[k] = cs, bst[k] = cd = dr, --cdx;
            } else {
                cs = row[k], cd = bst[k], cdx = dx_of(k, cs);
            }
        }
    }
    for (int j = h - 1; j >= 0; --j) {
        SiteXY* row = near.data() + std::size_t(j) * w;
        const SiteXY* up = j + 1 < h ? row + w : nullptr;
        // Candidates m: the first nearest of the cell's own site, up-right, up, up-left; the
        // right neighbour (relaxed after its own, before the row above) wins when no farther
        // than t: nearer than its own site (t = d - 1), or no farther than one from above.
        auto scalar = [&](int i) {
            SiteXY s = row[i];
            std::int32_t d = d2(i, j, s), t = d - 1;
            if (up) {
                if (i + 1 < w) {
                    const std::int32_t e = d2(i, j, up[i + 1]);
                    if (e < d) d = t = e, s = up[i + 1];
                }
                const std::int32_t e = d2(i, j, up[i]);
                if (e < d) d = t = e, s = up[i];
                if (i > 0) {
                    const std::int32_t e2 = d2(i, j, up[i - 1]);
                    if (e2 < d) d = t = e2, s = up[i - 1];
                }
            }
            cand[i] = s, cd32[i] = d, ct32[i] = t;
        };
        int i = 0;
#if defined(__SSE2__)
        if (up) {
            scalar(0);
            const __m128i one = _mm_set1_epi32(1);
            for (i = 1; i + 4 <= w - 1; i += 4) {
                const __m128i ij = ij_of(i, j);
                __m128i s = load(row + i), d = dist4(ij, s), t = _mm_sub_epi32(d, one);
                __m128i e = load(up + i + 1), de = dist4(ij, e), b = _mm_cmplt_epi32(de, d);
                s = sel(b, e, s), d = sel(b, de, d), t = sel(b, de, t);
                e = load(up + i), de = dist4(ij, e), b = _mm_cmplt_epi32(de, d);
                s = sel(b, e, s), d = sel(b, de, d), t = sel(b, de, t);
                e = load(up + i - 1), de = dist4(ij, e), b = _mm_cmplt_epi32(de, d);
                s = sel(b, e, s), d = sel(b, de, d), t = sel(b, de, t);
                _mm_storeu_si128(reinterpret_cast<__m128i*>(cand + i), s);
                _mm_storeu_si128(reinterpret_cast<__m128i*>(cd32 + i), d);
                _mm_storeu_si128(reinterpret_cast<__m128i*>(ct32 + i), t);
            }
        }
#endif
        for (; i < w; ++i) scalar(i);
        // Right to left.
        SiteXY cs = cand[w - 1];
        D cd = wide(cd32[w - 1]), cdx = dx_of(w - 1, cs);
        row[w - 1] = cs, bst[w - 1] = cd;
        for (int k = w - 2; k >= 0; --k) {
            const D dr = cd + 1 - 2 * cdx;
            if (dr <= D(ct32[k])) {
                cd = dr, --cdx;
            } else {
                cs = cand[k], cd = wide(cd32[k]), cdx = dx_of(k, cs);
            }
            row[k] = cs, bst[k] = cd;
        }
        // Left to right: strictly nearer only.
        cs = row[0], cd = bst[0], cdx = dx_of(0, cs);
        for (int k = 1; k < w; ++k) {
            const D dl = cd + 2 * cdx + 1;
            if (dl < bst[k]) {
                row[k] = cs, bst[k] = cd = dl, ++cdx;
            } else {
                cs = row[k], cd = bst[k], cdx = dx_of(k, cs);
            }
        }
    }
}

}  // namespace fab::cleancolor
