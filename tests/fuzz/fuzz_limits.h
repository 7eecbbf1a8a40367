// Limits for the fuzz targets: small enough that no input can exhaust memory, so only real
// bugs (crashes, sanitizer reports, exceptions other than InputError) surface.
#pragma once
#include "core/mesh_io.h"

inline fab::MeshReadLimits fuzz_limits() {
    fab::MeshReadLimits lim;
    lim.max_triangles = 200'000;
    lim.max_inflated_bytes = 16 << 20;
    lim.max_entries = 64;
    return lim;
}
