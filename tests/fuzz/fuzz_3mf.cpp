// libFuzzer target: 3MF. Input starting with "PK" is taken as the archive itself (fuzzes the
// ZIP reader); anything else is "model XML \0 Slic3r_PE_model.config XML" wrapped into a valid
// archive, so mutations reach the XML and 3MF logic past the CRC check.
#include <string>

#include "core/error.h"
#include "core/zip_writer.h"
#include "fuzz_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, size_t size) {
    std::string in(reinterpret_cast<const char*>(data), size);
    if (in.compare(0, 2, "PK") != 0) {
        size_t nul = in.find('\0');
        std::vector<fab::ZipFile> files = {{"3D/3dmodel.model", in.substr(0, nul)}};
        if (nul != std::string::npos)
            files.push_back({"Metadata/Slic3r_PE_model.config", in.substr(nul + 1)});
        in = fab::make_zip(files, size % 2 == 0);
    }
    try {
        fab::Model model = fab::parse_3mf(in, "fuzz.3mf", fuzz_limits());
        for (const fab::Volume& v : model.volumes) fab::check_mesh(v.mesh);
    } catch (const fab::InputError&) {
    }
    return 0;
}
