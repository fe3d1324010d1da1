// Importers: glTF 2.0 (.gltf, .glb) through tinygltf, and BVH motion capture.
// Each fills an Asset and validates it; on failure it logs a message naming the
// file and the problem, returns the code and leaves the asset empty.
#pragma once
#include "mlod/core/model.hpp"

namespace mlod {

struct ImportOptions {
    // Key rate for clips whose source keys are not uniform; 0 picks the densest
    // sampler's rate (or 30 Hz when there is none). Uniform sources keep their own rate.
    float resample_rate = 0.0f;
    // glTF: load only the nodes that use this mesh index (one LoD level of a baked file);
    // -1: every mesh node except the coarser MSFT_lod levels (level 0 of a baked file).
    int32_t only_mesh = -1;
};

// Dispatches on the extension (.gltf, .glb, .bvh; case-insensitive).
Result loadAsset(const char* path, const ImportOptions& options, const Logger& log, Asset& out);

Result importGltf(const char* path, const ImportOptions& options, const Logger& log, Asset& out);
Result importBvh(const char* path, const ImportOptions& options, const Logger& log, Asset& out);

}  // namespace mlod
