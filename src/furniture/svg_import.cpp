// The SVG side of part_import.h: shapes and paths in the document's user units, through their
// transforms, scaled to millimetres by the root's width/height and viewBox (CSS units: 96 px per
// inch when the size is not given), y turned upwards.
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/xml_lite.h"
#include "furniture/flatten.h"
#include "furniture/part_import.h"

namespace fab::furniture {

namespace {

constexpr double kMmPerPx = 25.4 / 96;

// x' = a x + c y + e, y' = b x + d y + f (SVG's matrix(a b c d e f)).
struct Affine2 {
    double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
    Vec2 apply(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
    Affine2 then(const Affine2& o) const {  // this first, then o
        return {o.a * a + o.c * b, o.b * a + o.d * b,       o.a * c + o.c * d,
                o.b * c + o.d * d, o.a * e + o.c * f + o.e, o.b * e + o.d * f + o.f};
    }
    double norm() const { return std::sqrt(a * a + b * b + c * c + d * d); }  // >= stretch
};

class Scanner {
  public:
    Scanner(std::string_view s, const std::string& file, const char* what)
        : s_(s), file_(file), what_(what) {}
    void skip() {
        while (k_ < s_.size() && (std::isspace((unsigned char)s_[k_]) || s_[k_] == ',')) ++k_;
    }
    bool done() {
        skip();
        return k_ >= s_.size();
    }
    bool number_next() {
        skip();
        return k_ < s_.size() && (std::isdigit((unsigned char)s_[k_]) || s_[k_] == '-' ||
                                  s_[k_] == '+' || s_[k_] == '.');
    }
    char letter() {
        skip();
        return k_ < s_.size() && std::isalpha((unsigned char)s_[k_]) ? s_[k_++] : 0;
    }
    double number() {
        skip();
        size_t j = k_;
        if (j < s_.size() && (s_[j] == '-' || s_[j] == '+')) ++j;
        bool dot = false;
        while (j < s_.size() && (std::isdigit((unsigned char)s_[j]) || (s_[j] == '.' && !dot)))
            dot = dot || s_[j] == '.', ++j;
        if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
            size_t e = j + 1;
            if (e < s_.size() && (s_[e] == '-' || s_[e] == '+')) ++e;
            if (e < s_.size() && std::isdigit((unsigned char)s_[e])) {
                j = e;
                while (j < s_.size() && std::isdigit((unsigned char)s_[j])) ++j;
            }
        }
        double v = 0;
        if (!parse_double(s_.substr(k_, j - k_), v)) fail();
        k_ = j;
        return v;
    }
    bool flag() {
        skip();
        if (k_ >= s_.size() || (s_[k_] != '0' && s_[k_] != '1')) fail();
        return s_[k_++] == '1';
    }
    [[noreturn]] void fail() const {
        throw InputError(file_, std::string("bad ") + what_ + " near " + quote(s_.substr(k_, 30)));
    }

  private:
    std::string_view s_;
    const std::string& file_;
    const char* what_;
    size_t k_ = 0;
};

Affine2 parse_transform(std::string_view s, const std::string& file) {
    Affine2 m;
    // name(args) groups, separated by spaces or commas.
    size_t k = 0;
    while ((k = s.find_first_not_of(" \t\r\n,", k)) != s.npos) {
        size_t open = s.find('(', k), close = s.find(')', k);
        if (open == s.npos || close == s.npos || close < open)
            throw InputError(file, "bad transform " + quote(s));
        std::string name(s.substr(k, open - k));
        while (!name.empty() && std::isspace((unsigned char)name.back())) name.pop_back();
        Scanner args(s.substr(open + 1, close - open - 1), file, "transform");
        std::vector<double> v;
        while (!args.done()) v.push_back(args.number());
        Affine2 t;
        auto need = [&](size_t lo, size_t hi) {
            if (v.size() < lo || v.size() > hi) throw InputError(file, "bad transform " + quote(s));
        };
        if (name == "matrix") {
            need(6, 6);
            t = {v[0], v[1], v[2], v[3], v[4], v[5]};
        } else if (name == "translate") {
            need(1, 2);
            t.e = v[0], t.f = v.size() > 1 ? v[1] : 0;
        } else if (name == "scale") {
            need(1, 2);
            t.a = v[0], t.d = v.size() > 1 ? v[1] : v[0];
        } else if (name == "rotate") {
            need(1, 3);
            if (v.size() == 2) throw InputError(file, "bad transform " + quote(s));
            const double r = deg2rad(v[0]), cx = v.size() == 3 ? v[1] : 0,
                         cy = v.size() == 3 ? v[2] : 0;
            Affine2 rot{std::cos(r), std::sin(r), -std::sin(r), std::cos(r), 0, 0};
            t = Affine2{1, 0, 0, 1, -cx, -cy}.then(rot).then(Affine2{1, 0, 0, 1, cx, cy});
        } else if (name == "skewX") {
            need(1, 1);
            t.c = std::tan(deg2rad(v[0]));
        } else if (name == "skewY") {
            need(1, 1);
            t.b = std::tan(deg2rad(v[0]));
        } else {
            throw InputError(file, "unknown transform " + quote(name));
        }
        m = t.then(m);  // the list applies right to left: the last one acts first
        k = close + 1;
    }
    return m;
}

// A length in mm (for the root's width/height); false for percentages or nothing.
bool length_mm(const std::string* s, double& mm, const std::string& file) {
    if (!s || s->empty()) return false;
    size_t n = 0;
    while (n < s->size() && (std::isdigit((unsigned char)(*s)[n]) || std::strchr("+-.eE", (*s)[n])))
        ++n;
    double v = 0;
    if (!parse_double(s->substr(0, n), v) || !(v > 0))
        throw InputError(file, "bad svg size " + quote(*s));
    std::string unit = s->substr(n);
    while (!unit.empty() && std::isspace((unsigned char)unit.back())) unit.pop_back();
    if (unit == "%") return false;
    const double per = unit == "mm"                   ? 1
                       : unit == "cm"                 ? 10
                       : unit == "in"                 ? 25.4
                       : unit == "pt"                 ? 25.4 / 72
                       : unit == "pc"                 ? 25.4 / 6
                       : unit == "px" || unit.empty() ? kMmPerPx
                                                      : -1;
    if (per < 0) throw InputError(file, "unknown unit in svg size " + quote(*s));
    mm = v * per;
    return true;
}

// The endpoint arc of SVG paths (implementation notes F.6.5) appended to `out`.
void append_svg_arc(Path& out, Vec2 p0, double rx, double ry, double phi_deg, bool large,
                    bool sweep, Vec2 p1, double tol) {
    rx = std::abs(rx), ry = std::abs(ry);
    if (rx == 0 || ry == 0 || p0 == p1) {
        out.push_back(p1);
        return;
    }
    const double phi = deg2rad(phi_deg), cp = std::cos(phi), sp = std::sin(phi);
    const double dx = (p0.x - p1.x) / 2, dy = (p0.y - p1.y) / 2;
    const double x1 = cp * dx + sp * dy, y1 = -sp * dx + cp * dy;
    const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
    if (lambda > 1) rx *= std::sqrt(lambda), ry *= std::sqrt(lambda);
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    double coef = den > 0 ? std::sqrt(std::max(0.0, num / den)) : 0;
    if (large == sweep) coef = -coef;
    const double cx1 = coef * rx * y1 / ry, cy1 = -coef * ry * x1 / rx;
    const Vec2 c{cp * cx1 - sp * cy1 + (p0.x + p1.x) / 2, sp * cx1 + cp * cy1 + (p0.y + p1.y) / 2};
    auto angle = [](double ux, double uy, double vx, double vy) {
        return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
    };
    const double t0 = angle(1, 0, (x1 - cx1) / rx, (y1 - cy1) / ry);
    double dt = angle((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry);
    if (!sweep && dt > 0) dt -= 2 * kPi;
    if (sweep && dt < 0) dt += 2 * kPi;
    const size_t first = out.size();
    append_ellipse(out, c, rx, ry, phi, t0, dt, tol);
    out.erase(out.begin() + long(first));
    out.back() = p1;
}

struct PathBuilder {
    std::vector<DrawingPiece> pieces;
    Path cur;
    void finish(bool closed) {
        if (cur.size() >= 2) pieces.push_back({cur, closed, ""});
        cur.clear();
    }
};

std::vector<DrawingPiece> parse_path(std::string_view d, const std::string& file, double tol) {
    Scanner sc(d, file, "path data");
    PathBuilder b;
    Vec2 p, start, ctrl;  // current point, subpath start, last control point
    char cmd = 0, prev = 0;
    auto is = [](char c, const char* set) { return c && std::strchr(set, c) != nullptr; };
    while (!sc.done()) {
        if (!sc.number_next()) cmd = sc.letter();
        if (!cmd) sc.fail();
        const bool rel = std::islower((unsigned char)cmd) != 0;
        const char up = char(std::toupper((unsigned char)cmd));
        auto pt = [&] {
            double x = sc.number(), y = sc.number();
            return rel ? Vec2{p.x + x, p.y + y} : Vec2{x, y};
        };
        if (up != 'M' && up != 'Z' && b.cur.empty()) b.cur.push_back(p);  // drawing on after Z
        switch (up) {
            case 'M':
                b.finish(false);
                p = start = pt();
                b.cur.push_back(p);
                cmd = rel ? 'l' : 'L';  // further pairs are line-tos
                break;
            case 'Z':
                b.finish(true);
                p = start;
                break;
            case 'L':
                p = pt(), b.cur.push_back(p);
                break;
            case 'H':
                p.x = rel ? p.x + sc.number() : sc.number(), b.cur.push_back(p);
                break;
            case 'V':
                p.y = rel ? p.y + sc.number() : sc.number(), b.cur.push_back(p);
                break;
            case 'C':
            case 'S': {
                const Vec2 c1 = up == 'C' ? pt() : is(prev, "CS") ? p * 2 - ctrl : p;
                const Vec2 c2 = pt(), e = pt();
                append_cubic(b.cur, p, c1, c2, e, tol);
                ctrl = c2, p = e;
                break;
            }
            case 'Q':
            case 'T': {
                const Vec2 q = up == 'Q' ? pt() : is(prev, "QT") ? p * 2 - ctrl : p;
                const Vec2 e = pt();
                append_cubic(b.cur, p, p + (q - p) * (2.0 / 3), e + (q - e) * (2.0 / 3), e, tol);
                ctrl = q, p = e;
                break;
            }
            case 'A': {
                const double rx = sc.number(), ry = sc.number(), rot = sc.number();
                const bool large = sc.flag(), sweep = sc.flag();
                const Vec2 e = pt();
                append_svg_arc(b.cur, p, rx, ry, rot, large, sweep, e, tol);
                p = e;
                break;
            }
            default:
                sc.fail();
        }
        prev = up;
    }
    b.finish(false);
    return b.pieces;
}

double attr(const XmlReader& x, const char* key, double fallback, const std::string& file) {
    const std::string* s = x.attribute(key);
    if (!s) return fallback;
    std::string v = *s;
    if (v.size() > 2 && v.substr(v.size() - 2) == "px") v.resize(v.size() - 2);
    double d = 0;
    if (!parse_double(v, d))
        throw InputError(
            file, "<" + std::string(x.name()) + "> " + key + " is not a number: " + quote(*s));
    return d;
}

std::vector<double> numbers(const std::string* s, const std::string& file) {
    std::vector<double> v;
    if (!s) return v;
    Scanner sc(*s, file, "points");
    while (!sc.done()) v.push_back(sc.number());
    return v;
}

// The pieces of one shape element in its own user units.
std::vector<DrawingPiece> shape_pieces(const XmlReader& x, const std::string& file, double tol) {
    const std::string_view n = x.name();
    if (n == "path") {
        const std::string* d = x.attribute("d");
        return d ? parse_path(*d, file, tol) : std::vector<DrawingPiece>{};
    }
    DrawingPiece piece{{}, true, ""};
    if (n == "rect") {
        const double X = attr(x, "x", 0, file), Y = attr(x, "y", 0, file);
        const double W = attr(x, "width", 0, file), H = attr(x, "height", 0, file);
        double rx = attr(x, "rx", -1, file), ry = attr(x, "ry", -1, file);
        if (rx < 0) rx = std::max(ry, 0.0);
        if (ry < 0) ry = rx;
        rx = std::min(rx, W / 2), ry = std::min(ry, H / 2);
        if (!(W > 0 && H > 0)) return {};
        const std::array<Vec2, 4> c{Vec2{X + W - rx, Y + ry}, Vec2{X + W - rx, Y + H - ry},
                                    Vec2{X + rx, Y + H - ry}, Vec2{X + rx, Y + ry}};
        for (int k = 0; k < 4; ++k)  // corners from the top right one (y down), quarter turns
            append_ellipse(piece.points, c[size_t(k)], rx, ry, 0, (k - 1) * kPi / 2, kPi / 2, tol);
    } else if (n == "circle" || n == "ellipse") {
        const double r = attr(x, "r", 0, file);
        const double rx = n == "circle" ? r : attr(x, "rx", 0, file),
                     ry = n == "circle" ? r : attr(x, "ry", 0, file);
        if (!(rx > 0 && ry > 0)) return {};
        append_ellipse(piece.points, {attr(x, "cx", 0, file), attr(x, "cy", 0, file)}, rx, ry, 0, 0,
                       2 * kPi, tol, false);
    } else if (n == "line") {
        piece.closed = false;
        piece.points = {{attr(x, "x1", 0, file), attr(x, "y1", 0, file)},
                        {attr(x, "x2", 0, file), attr(x, "y2", 0, file)}};
    } else if (n == "polygon" || n == "polyline") {
        const std::vector<double> v = numbers(x.attribute("points"), file);
        for (size_t k = 0; k + 1 < v.size(); k += 2) piece.points.push_back({v[k], v[k + 1]});
        piece.closed = n == "polygon";
    } else {
        return {};
    }
    return {piece};
}

bool skipped_subtree(std::string_view n) {
    return n == "defs" || n == "clipPath" || n == "mask" || n == "symbol" || n == "pattern" ||
           n == "marker" || n == "metadata" || n == "text" || n == "style" || n == "title" ||
           n == "desc" || n == "foreignObject";
}

// Drops a <!DOCTYPE ...> without an internal subset (Illustrator writes one); XmlReader
// refuses declarations.
std::string without_doctype(std::string text) {
    const size_t k = text.find("<!DOCTYPE");
    if (k == text.npos) return text;
    const size_t end = text.find('>', k);
    if (end == text.npos || text.substr(k, end - k).find('[') != text.npos) return text;
    return text.erase(k, end + 1 - k);
}

}  // namespace

std::vector<ImportedPart> parse_svg_parts(const std::string& raw, const std::string& file,
                                          const ImportParams& p) {
    const std::string text = without_doctype(raw);
    XmlReader x(text, file);
    std::vector<Affine2> ctm;
    std::vector<std::string> layers;
    std::vector<DrawingPiece> pieces;
    int skip_depth = 0;
    bool root = true;
    for (XmlReader::Token t = x.next(); t != XmlReader::Token::Eof; t = x.next()) {
        if (t == XmlReader::Token::End) {
            if (skip_depth > 0)
                --skip_depth;
            else if (!ctm.empty())
                ctm.pop_back(), layers.pop_back();
            continue;
        }
        if (t != XmlReader::Token::Start) continue;
        if (skip_depth == 0 && x.name() == "use")
            x.fail("<use> (a clone) is not read: unlink the clones first");
        if (skip_depth > 0 || skipped_subtree(x.name())) {
            ++skip_depth;
            continue;
        }
        Affine2 m = ctm.empty() ? Affine2{} : ctm.back();
        if (root) {
            if (x.name() != "svg") x.fail("expected an <svg> root element");
            root = false;
            // User units to mm, y up: viewBox origin to 0, then the size's scale.
            double w = 0, h = 0, vx = 0, vy = 0, vw = 0, vh = 0;
            const bool has_w = length_mm(x.attribute("width"), w, file),
                       has_h = length_mm(x.attribute("height"), h, file);
            const std::vector<double> vb = numbers(x.attribute("viewBox"), file);
            if (!vb.empty() && (vb.size() != 4 || !(vb[2] > 0 && vb[3] > 0))) x.fail("bad viewBox");
            if (vb.size() == 4) vx = vb[0], vy = vb[1], vw = vb[2], vh = vb[3];
            double sx = kMmPerPx, sy = kMmPerPx;
            if (vw > 0) {
                if (has_w) sx = w / vw;
                if (has_h) sy = h / vh;
                if (has_w && !has_h) sy = sx;
                if (has_h && !has_w) sx = sy;
            }
            m = Affine2{1, 0, 0, 1, -vx, -vy}.then(Affine2{sx, 0, 0, -sy, 0, 0});
        }
        if (const std::string* tr = x.attribute("transform"))
            m = parse_transform(*tr, file).then(m);
        std::string layer = layers.empty() ? "" : layers.back();
        if (layer.empty() && x.name() == "g") {
            const std::string* label = x.attribute("inkscape:label");
            const std::string* id = x.attribute("id");
            layer = label ? *label : id ? *id : "";
        }
        ctm.push_back(m);
        layers.push_back(layer);
        const double tol = p.tolerance / std::max(m.norm() / std::sqrt(2.0), 1e-12);
        for (DrawingPiece& d : shape_pieces(x, file, tol)) {
            for (Vec2& v : d.points) v = m.apply(v);
            d.layer = layer;
            if (const std::string* id = x.attribute("id"); id && layer.empty()) d.layer = *id;
            pieces.push_back(std::move(d));
        }
    }
    return parts_from_pieces(std::move(pieces), file, p);
}

std::vector<ImportedPart> read_svg_parts(const std::string& file, const ImportParams& p) {
    return parse_svg_parts(read_file(file), file, p);
}

}  // namespace fab::furniture
