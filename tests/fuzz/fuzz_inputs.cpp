// libFuzzer target: the three remaining JSON inputs — a nesting instance, a topopt problem and a
// shelf spec — each parsed from the same bytes (the first byte picks which).
#include <string>

#include "core/error.h"
#include "core/json_io.h"
#include "furniture/nest.h"
#include "shelf/spec.h"
#include "topopt/problem_json.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    if (size == 0) return 0;
    try {
        fab::Json j = fab::parse_json(
            std::string(reinterpret_cast<const char*>(data) + 1, size - 1), "fuzz.json");
        switch (data[0] % 3) {
            case 0:
                fab::furniture::parse_nest_instance(j, "fuzz.json");
                break;
            case 1:
                fab::topopt::problem_from_json(j, "fuzz.json");
                break;
            default:
                fab::shelf::parse_spec(j, "fuzz.json");
                break;
        }
    } catch (const fab::InputError&) {
    }
    return 0;
}
