// libFuzzer target: furniture designs — parameters, muparser expressions, parts and constraints —
// parsed, compiled and evaluated at the initial parameter values.
#include <string>

#include "core/error.h"
#include "core/json_io.h"
#include "furniture/design.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::Json j =
            fab::parse_json(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
        fab::furniture::Design d = fab::furniture::parse_design(j, "fuzz.json");
        fab::furniture::DesignModel model(d);
        std::vector<double> x = model.initial();
        model.evaluate(x);
        model.constraints(x);
    } catch (const fab::InputError&) {
    }
    return 0;
}
