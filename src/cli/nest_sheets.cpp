#include "cli/nest_sheets.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/checked.h"
#include "core/error.h"
#include "core/json_io.h"
#include "core/outputs.h"
#include "core/progress.h"
#include "core/xml_lite.h"
#include "furniture/cutting_plan.h"
#include "furniture/part_import.h"

namespace fab::cli {

namespace {

bool ends_with(std::string s, const std::string& tail) {
    for (char& c : s) c = char(std::tolower((unsigned char)c));
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

furniture::SheetKind parse_sheet(const std::string& text, const std::string& file) {
    furniture::SheetKind k;
    const size_t x = text.find_first_of("xX"), colon = text.find(':');
    long long count = -1;
    if (x == text.npos || !parse_double(text.substr(0, x), k.w) ||
        !parse_double(text.substr(x + 1, colon == text.npos ? text.npos : colon - x - 1), k.h) ||
        (colon != text.npos && !parse_int(text.substr(colon + 1), count)))
        throw InputError(file, "sheet " + quote(text) + ": expected WxH or WxH:COUNT (mm)");
    checked(k.w, {1e-3, 1e6}, "sheet width (mm)", file);
    checked(k.h, {1e-3, 1e6}, "sheet height (mm)", file);
    if (colon != text.npos && (count < 1 || count > 100000))
        throw InputError(file, "sheet " + quote(text) + ": COUNT must be 1..100000");
    k.count = int(count);
    return k;
}

std::vector<double> parse_rotations(const std::string& text, const std::string& file) {
    std::vector<double> r;
    size_t k = 0;
    while (k <= text.size()) {
        const size_t comma = std::min(text.find(',', k), text.size());
        double d = 0;
        if (!parse_double(text.substr(k, comma - k), d))
            throw InputError(file,
                             "rotations " + quote(text) + ": expected degrees separated by commas");
        r.push_back(checked(d, {-360, 360}, "rotation (degrees)", file));
        k = comma + 1;
    }
    return r;
}

std::vector<furniture::SheetPart> drawing_parts(const std::string& file, const std::string& layer,
                                                int copies, const std::vector<double>& rotations) {
    std::vector<furniture::SheetPart> out;
    for (furniture::ImportedPart& p : furniture::read_parts(file)) {
        if (!layer.empty() && p.layer != layer) continue;
        out.push_back({p.name, file, std::move(p.shape), copies, rotations});
    }
    if (out.empty()) throw InputError(file, "no part on layer " + quote(layer));
    return out;
}

struct Job {
    std::vector<furniture::SheetPart> parts;
    std::vector<furniture::SheetKind> kinds;
    std::vector<std::string> inputs;
};

// A job file: {"sheets": [{"width", "height", "count"}], "spacing", "margin", "kerf",
// "parts": [{"file", "layer", "copies", "rotations": [degrees]}]}, files relative to it.
void read_job(const std::string& path, Job& job, SheetOptions& o, double& spacing) {
    const Json j = read_json_file(path);
    if (!j.is_object() || !j.contains("parts") || !j["parts"].is_array() || j["parts"].empty())
        throw InputError(path, "a nesting job needs a non-empty 'parts' array");
    spacing = checked(get_number_or(j, "spacing", spacing, "", path), {0, 1e4}, "spacing", path);
    o.params.margin =
        checked(get_number_or(j, "margin", o.params.margin, "", path), {0, 1e4}, "margin", path);
    o.kerf = checked(get_number_or(j, "kerf", o.kerf, "", path), {0, 100}, "kerf", path);
    if (j.contains("sheets")) {
        if (!j["sheets"].is_array()) throw InputError(path, "'sheets' must be an array");
        for (const Json& s : j["sheets"]) {
            const std::string t =
                std::to_string(get_number(s, "width", "sheets[]", path)) + "x" +
                std::to_string(get_number(s, "height", "sheets[]", path)) +
                (s.contains("count")
                     ? ":" + std::to_string(long(get_number(s, "count", "sheets[]", path)))
                     : "");
            job.kinds.push_back(parse_sheet(t, path));
        }
    }
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    const std::vector<double> default_rot = parse_rotations(o.rotations, "");
    int index = 0;
    for (const Json& e : j["parts"]) {
        const std::string where = "parts[" + std::to_string(index++) + "]";
        const std::string file = get_string_or(e, "file", "", where, path);
        if (file.empty()) throw InputError(path, where + ": 'file' names the drawing");
        const int copies = int(checked(get_number_or(e, "copies", o.copies, where, path),
                                       {0, 10000}, where + ".copies", path));
        std::vector<double> rot = default_rot;
        if (e.contains("rotations")) {
            rot.clear();
            if (!e["rotations"].is_array() || e["rotations"].empty())
                throw InputError(path, where + ".rotations: expected an array of degrees");
            for (const Json& r : e["rotations"]) {
                if (!r.is_number()) throw InputError(path, where + ".rotations: expected numbers");
                rot.push_back(checked(r.get<double>(), {-360, 360}, where + ".rotations", path));
            }
        }
        const std::string full = (dir / file).string();
        job.inputs.push_back(full);
        for (furniture::SheetPart& p :
             drawing_parts(full, get_string_or(e, "layer", "", where, path), copies, rot))
            job.parts.push_back(std::move(p));
    }
}

Json placement_json(const std::vector<furniture::SheetPart>& parts, const furniture::SheetLayout& l,
                    size_t i) {
    const furniture::SheetPlacement& pl = l.placements[i];
    return {{"part", parts[size_t(pl.part)].name},
            {"rotation", pl.rotation},
            {"translation", {pl.translation.x, pl.translation.y}},
            {"inside", pl.host >= 0 ? Json(parts[size_t(l.placements[size_t(pl.host)].part)].name)
                                    : Json(nullptr)}};
}

// Writes STEM_k.dxf / STEM_k.svg per sheet (staged in `outputs`) and returns the summary.
Json write_sheets(const std::vector<furniture::SheetPart>& parts,
                  const std::vector<furniture::SheetKind>& kinds, const furniture::SheetLayout& l,
                  const std::string& stem, double kerf, Outputs& outputs) {
    Json sheets = Json::array();
    const std::string base = std::filesystem::path(stem).filename().string();
    for (size_t s = 0; s < l.sheets.size(); ++s) {
        const furniture::SheetKind& k = kinds[size_t(l.sheets[s])];
        std::vector<furniture::PlacedPart> placed;
        Json list = Json::array();
        double a = 0;
        for (size_t i = 0; i < l.placements.size(); ++i) {
            if (l.placements[i].sheet != int(s)) continue;
            const furniture::SheetPart& part = parts[size_t(l.placements[i].part)];
            placed.push_back({part.name, 0, furniture::placed_part(part, l.placements[i]), {}});
            a += area(part.shape);
            list.push_back(placement_json(parts, l, i));
        }
        furniture::PlanOptions po;
        po.kerf = kerf;
        char tag_buf[32];  // (std::string "_" + ... trips GCC 12's -Wrestrict false positive)
        std::snprintf(tag_buf, sizeof tag_buf, "_%zu", s + 1);
        const std::string tag = tag_buf;
        write_file_atomic(outputs.file(stem + tag + ".dxf"),
                          furniture::cutting_dxf(placed, {{k.w, k.h}}, po));
        write_file_atomic(outputs.file(stem + tag + ".svg"),
                          furniture::cutting_svg(placed, {{k.w, k.h}}, po));
        sheets.push_back({{"sheet", s + 1},
                          {"width", k.w},
                          {"height", k.h},
                          {"dxf", base + tag + ".dxf"},
                          {"svg", base + tag + ".svg"},
                          {"usage", a / (k.w * k.h)},
                          {"parts", list}});
    }
    return sheets;
}

}  // namespace

bool is_sheet_job(const std::vector<std::string>& inputs) {
    if (inputs.size() != 1 || !ends_with(inputs[0], ".json")) return true;
    const Json j = read_json_file(inputs[0]);
    return j.is_object() && j.contains("parts") && !j.contains("strip_height");
}

int run_sheet_nest(const std::vector<std::string>& inputs, const std::string& output,
                   const furniture::NestParams& nest, SheetOptions o) {
    checked(o.params.margin, {0, 1e4}, "--margin");
    checked(o.kerf, {0, 100}, "--kerf");
    checked_int(o.copies, 0, 10000, "--copies");
    checked(o.params.simplify, {0, 10}, "--simplify");
    Job job;
    double spacing = nest.spacing;
    for (const std::string& in : inputs) {
        if (ends_with(in, ".json")) {
            read_job(in, job, o, spacing);
            job.inputs.push_back(in);
        } else {
            job.inputs.push_back(in);
            for (furniture::SheetPart& p :
                 drawing_parts(in, "", o.copies, parse_rotations(o.rotations, "")))
                job.parts.push_back(std::move(p));
        }
    }
    for (const std::string& s : o.sheets) job.kinds.push_back(parse_sheet(s, ""));
    if (job.kinds.empty())
        throw InputError("", "give the sheet size: --sheet WxH (mm), or 'sheets' in a job");
    Outputs outputs(job.inputs);
    const std::string summary = outputs.file(output + ".json");
    o.params.spacing = spacing + o.kerf;  // the compensated cut paths stay `spacing` apart
    o.params.margin += 0.5 * o.kerf;
    o.params.seconds = nest.seconds;
    o.params.seed = nest.seed;
    o.params.chains = nest.chains;
    const std::vector<furniture::SheetPart> parts = furniture::merge_identical(job.parts);
    furniture::check_sheet_parts(parts, job.kinds, o.params);
    furniture::SheetLayout l;
    naming_input(inputs[0], [&] {
        Progress bar("nest on sheets", 1000);
        l = furniture::nest_sheets(
            parts, job.kinds, o.params, [&](double t, int sheets, double remnant) {
                char note[96];
                std::snprintf(note, sizeof note, "%d sheets, remnant %.0f mm2", sheets, remnant);
                bar.set_note(note);
                bar.set(o.params.max_orders < 0 ? long(1000 * std::min(1.0, t / o.params.seconds))
                                                : 0);
            });
    });
    const furniture::SheetCheck c = furniture::check_sheet_layout(parts, job.kinds, l, o.params);
    if (!c.ok()) {
        std::fprintf(stderr,
                     "fabsynth: internal error: sheets failed validation (%d overlaps, %d too "
                     "close, %d outside, %d missing)\n",
                     c.overlapping_pairs, c.too_close_pairs, c.outside, c.missing);
        return 1;
    }
    Json rep{{"sheet_count", l.sheets.size()},
             {"sheets_by_area", furniture::sheets_by_area(parts, job.kinds)},
             {"usage", l.usage},
             {"remnant",
              {{"x", l.remnant.x}, {"y", l.remnant.y}, {"w", l.remnant.w}, {"h", l.remnant.h}}},
             {"spacing", spacing},
             {"margin", o.params.margin - 0.5 * o.kerf},
             {"kerf", o.kerf},
             {"orders", l.orders},
             {"repacked_sheets", l.repacked},
             {"seconds", l.seconds},
             {"validated", true}};
    rep["sheets"] = write_sheets(parts, job.kinds, l, output, o.kerf, outputs);
    write_json_file(summary, rep);
    outputs.commit();
    long copies = 0;
    for (const furniture::SheetPart& p : parts) copies += p.copies;
    std::printf(
        "%ld parts on %zu sheets (%d by area), usage %.2f %%, remnant %.0f x %.0f mm (%.1f s)\n",
        copies, l.sheets.size(), furniture::sheets_by_area(parts, job.kinds), 100 * l.usage,
        l.remnant.w, l.remnant.h, l.seconds);
    return 0;
}

}  // namespace fab::cli
