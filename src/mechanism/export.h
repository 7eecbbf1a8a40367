// Writing a mechanism run: mechanism.3mf (every part placed as printed, one object each),
// parts/<name>.stl, layout.json (graph, edge kinds and orientations, intervals), frames.json
// (part transforms per frame), layout.svg (the mechanism graph like thesis Fig. 2.3 and the
// depth intervals as bars), report.json. Every file is written atomically.
#pragma once
#include <string>

#include "mechanism/pipeline.h"

namespace fab::mechanism {

struct ExportResult {
    bool wrote_3mf = false;
    std::string note_3mf;  // why mechanism.3mf is missing, when it is
};

ExportResult write_outputs(const PipelineResult& r, const std::string& outdir, const Json& report);

Json layout_json(const PipelineResult& r);
Json frames_json(const PipelineResult& r);
std::string layout_svg(const PipelineResult& r);
std::string file_name(const std::string& part_name);  // safe file name for a part

}  // namespace fab::mechanism
