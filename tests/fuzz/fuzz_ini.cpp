// libFuzzer target: PrusaSlicer .ini profiles as `slice --config` reads them (key = value lines,
// every value parsed by its setting's type).
#include <unistd.h>

#include <cstdio>
#include <string>

#include "core/error.h"
#include "slicer/settings.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    static const std::string path = "/dev/shm/fabsynth_fuzz_" + std::to_string(getpid()) + ".ini";
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
        fab::slicer::SettingsLoader loader;
        loader.load_ini(path);
    } catch (const fab::InputError&) {
    }
    return 0;
}
