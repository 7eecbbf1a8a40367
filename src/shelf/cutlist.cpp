#include "shelf/cutlist.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/error.h"

namespace fab::shelf {
namespace {

// Bins of capacity C = length + kerf holding items of size length_i + kerf.
struct Search {
    std::vector<double> size;  // sorted decreasing
    double capacity = 0;
    long nodes = 0, limit = 0;
    int best = 0;
    std::vector<int> best_assign, assign;
    std::vector<double> free;
    double remaining = 0;
    bool aborted = false;

    void run(size_t i, int bins) {
        if (++nodes > limit) {
            aborted = true;
            return;
        }
        if (i == size.size()) {
            if (bins < best) {
                best = bins;
                best_assign = assign;
            }
            return;
        }
        double open_free = 0;
        for (int b = 0; b < bins; ++b) open_free += free[b];
        int lb = bins + int(std::ceil(std::max(0.0, remaining - open_free) / capacity - 1e-9));
        if (lb >= best) return;
        remaining -= size[i];
        for (int b = 0; b < bins && !aborted; ++b) {
            if (free[b] + 1e-9 < size[i]) continue;
            bool seen = false;  // bins with the same free space are interchangeable
            for (int q = 0; q < b; ++q)
                if (std::abs(free[q] - free[b]) < 1e-9) seen = true;
            if (seen) continue;
            free[b] -= size[i];
            assign[i] = b;
            run(i + 1, bins);
            free[b] += size[i];
        }
        if (!aborted && bins + 1 < best) {
            free[bins] = capacity - size[i];
            assign[i] = bins;
            run(i + 1, bins + 1);
        }
        remaining += size[i];
    }
};

}  // namespace

double CutList::waste_percent() const {
    double used = 0;
    for (const CutPiece& p : pieces) used += p.length;
    double total = double(bars.size()) * stock.length;
    return total > 0 ? 100.0 * (total - used) / total : 0.0;
}

double CutList::offset(int bar, int k) const {
    double x = 0;
    for (int i = 0; i < k; ++i) x += pieces[bars[bar].pieces[i]].length + stock.kerf;
    return x;
}

CutList cut_pieces(const std::vector<CutPiece>& pieces, const Stock& stock, const CutParams& p) {
    CutList c;
    c.pieces = pieces;
    c.stock = stock;
    for (const CutPiece& q : pieces)
        if (q.length > stock.length + 1e-6)
            throw InputError("", "plank " + std::to_string(q.plank) + " (" +
                                     std::to_string(int(std::ceil(q.length))) +
                                     " mm) is longer than the stock planks");
    std::vector<int> order(pieces.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return pieces[a].length > pieces[b].length; });
    const double cap = stock.length + stock.kerf;
    // First-fit decreasing.
    std::vector<double> free;
    std::vector<int> ffd(pieces.size());
    double total = 0;
    for (size_t i = 0; i < order.size(); ++i) {
        double sz = pieces[order[i]].length + stock.kerf;
        total += sz;
        size_t b = 0;
        while (b < free.size() && free[b] + 1e-9 < sz) ++b;
        if (b == free.size()) free.push_back(cap);
        free[b] -= sz;
        ffd[i] = int(b);
    }
    c.lower_bound = int(std::ceil(total / cap - 1e-9));
    std::vector<int> assign = ffd;
    int bins = int(free.size());
    c.optimal = bins <= c.lower_bound;
    if (!c.optimal && int(pieces.size()) <= p.exact_max_pieces) {
        Search s;
        for (int i : order) s.size.push_back(pieces[i].length + stock.kerf);
        s.capacity = cap;
        s.limit = p.node_limit;
        s.best = bins;
        s.best_assign = ffd;
        s.assign.assign(pieces.size(), 0);
        s.free.assign(pieces.size() + 1, 0);
        s.remaining = total;
        s.run(0, 0);
        bins = s.best;
        assign = s.best_assign;
        c.optimal = !s.aborted;
    }
    c.bars.resize(size_t(bins));
    for (size_t i = 0; i < order.size(); ++i) c.bars[size_t(assign[i])].pieces.push_back(order[i]);
    return c;
}

CutList shelf_cut_list(const Shelf& s, const CutParams& p) {
    std::vector<CutPiece> pieces;
    for (const Plank& q : s.planks) pieces.push_back({q.id, q.length});
    return cut_pieces(pieces, s.stock, p);
}

std::string cutlist_csv(const CutList& c) {
    std::string out = "stock_plank,piece,plank_id,length_mm,offset_mm\n";
    char buf[160];
    for (size_t b = 0; b < c.bars.size(); ++b)
        for (size_t k = 0; k < c.bars[b].pieces.size(); ++k) {
            const CutPiece& p = c.pieces[c.bars[b].pieces[k]];
            std::snprintf(buf, sizeof buf, "%zu,%zu,%d,%.1f,%.1f\n", b + 1, k + 1, p.plank,
                          p.length, c.offset(int(b), int(k)));
            out += buf;
        }
    return out;
}

std::string cutlist_svg(const CutList& c) {
    const double margin = 20, bar_h = 40, gap = 25;
    double w = c.stock.length + 2 * margin,
           h = margin * 2 + double(c.bars.size()) * (bar_h + gap) + 20;
    char buf[512];
    std::string out;
    std::snprintf(
        buf, sizeof buf,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
        "width=\"%.1fmm\" height=\"%.1fmm\" viewBox=\"0 0 %.1f %.1f\">\n",
        w, h, w, h);
    out += buf;
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"14\">%zu "
                  "stock planks of "
                  "%.0f mm, kerf %.1f mm, waste %.1f %%</text>\n",
                  margin, margin, c.bars.size(), c.stock.length, c.stock.kerf, c.waste_percent());
    out += buf;
    for (size_t b = 0; b < c.bars.size(); ++b) {
        double y = margin + 15 + double(b) * (bar_h + gap);
        std::snprintf(buf, sizeof buf,
                      "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#eeeeee\" "
                      "stroke=\"#000000\" stroke-width=\"1\"/>\n",
                      margin, y, c.stock.length, bar_h);
        out += buf;
        for (size_t k = 0; k < c.bars[b].pieces.size(); ++k) {
            const CutPiece& p = c.pieces[c.bars[b].pieces[k]];
            double x = margin + c.offset(int(b), int(k));
            std::snprintf(
                buf, sizeof buf,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#deb887\" "
                "stroke=\"#FF0000\" stroke-width=\"1\"/>\n"
                "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"12\">#%d "
                "%.0f</text>\n",
                x, y, p.length, bar_h, x + 4, y + bar_h / 2 + 4, p.plank, p.length);
            out += buf;
        }
    }
    out += "</svg>\n";
    return out;
}

}  // namespace fab::shelf
