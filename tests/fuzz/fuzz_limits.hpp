// Limits the import fuzzers run under: small enough that one input costs milliseconds (the
// fuzzer explores breadth, not a 16M-vertex mesh), large enough for every seed.
#pragma once
#include "mlod/io/import.hpp"

namespace mlod::fuzz {

inline ImportOptions importOptions() {
    ImportOptions o;
    o.limits.max_file_bytes = 1u << 21;
    o.limits.max_joints = 1024;
    o.limits.max_chain_depth = 1024;
    o.limits.max_vertices = 1u << 17;
    o.limits.max_triangles = 1u << 17;
    o.limits.max_clip_keys = 1u << 12;
    o.limits.max_clip_seconds = 600.0f;
    return o;
}

// What every import must leave: nothing on failure, a valid asset on success.
inline bool importKeptItsPromise(Result r, const Asset& a, const ImportOptions& o) {
    if (r != Result::Ok)
        return a.skeleton.jointCount() == 0 && a.clips.empty() && !a.hasMesh() && a.source_path.empty();
    return ok(validateAsset(a, "fuzz", Logger{}, o.limits));
}

}  // namespace mlod::fuzz
