// libFuzzer target: the G-code reader behind `slice --compare-gcode` and `slice --analyze`, which
// reads files written by other tools.
#include <string>

#include "core/error.h"
#include "slicer/gcode_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::slicer::summarize_gcode(
            fab::slicer::parse_gcode(std::string(reinterpret_cast<const char*>(data), size)));
    } catch (const fab::InputError&) {
    }
    return 0;
}
