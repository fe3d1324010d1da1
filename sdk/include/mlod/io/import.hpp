// Importers: glTF 2.0 (JSON or binary) through tinygltf, and BVH motion capture.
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
    // BVH states no unit: metres per BVH length unit (Asset::unit_metres). Lengths are kept
    // as the file has them; the unit converts errors to metres. 0.01 for centimetre files.
    float bvh_unit_metres = kCmuBvhUnitMetres;
    InputLimits limits;  // caps checked before anything grows (mlod/core/limits.hpp)
};

// Dispatches on the content, whatever the file is called (a VRM avatar is a GLB): the GLB
// magic "glTF", a JSON object, or the BVH keyword HIERARCHY.
Result loadAsset(const char* path, const ImportOptions& options, const Logger& log, Asset& out);

Result importGltf(const char* path, const ImportOptions& options, const Logger& log, Asset& out);
Result importBvh(const char* path, const ImportOptions& options, const Logger& log, Asset& out);
// InvalidArgument (logged) for a unit that is not a positive finite number.
Result checkImportOptions(const ImportOptions& options, const char* context, const Logger& log);

}  // namespace mlod
