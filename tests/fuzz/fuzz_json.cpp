// libFuzzer target: parse_json and the typed field access on whatever it returns.
#include <string>

#include "core/error.h"
#include "core/json_io.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    try {
        fab::Json j =
            fab::parse_json(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
        fab::get_number_or(j, "a", 0.0, "", "fuzz.json");
        if (j.is_object() && !j.empty())
            fab::get_number(j, j.begin().key().c_str(), "", "fuzz.json");
    } catch (const fab::InputError&) {
    }
    return 0;
}
