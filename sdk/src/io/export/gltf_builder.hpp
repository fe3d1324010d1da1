// Private to mlod_export: appends typed data to the one glTF buffer of a tinygltf::Model.
// Every block starts 4-byte aligned (glTF's rule for every component type we write).
#pragma once
#include <cstdint>
#include <vector>

#include <tiny_gltf.h>

#include "mlod/core/model.hpp"
#include "mlod/io/export.hpp"

namespace mlod::exporter {

class GltfBuilder {
public:
    GltfBuilder();

    tinygltf::Model& model() noexcept { return model_; }

    // A buffer view over a copy of `bytes`; target 0 (none), TINYGLTF_TARGET_ARRAY_BUFFER or
    // TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER. Returns the view's index.
    int addView(const void* bytes, size_t size, int target);

    // Tightly packed accessors, each over a view of its own (so no byteStride is needed).
    int addVec3(const Vec3* values, size_t count, int target, bool with_min_max);
    int addVec2(const Vec2* values, size_t count, int target);
    int addVec4(const float* values, size_t count, int target);  // count elements of 4 floats
    int addQuats(const Quat* values, size_t count);               // x, y, z, w
    int addMat4(const Mat4* values, size_t count);
    int addScalars(const float* values, size_t count, bool with_min_max);
    int addJoints(const uint16_t* joints, size_t count, bool as_bytes);  // count elements of 4
    int addIndices(const uint32_t* indices, size_t count);

private:
    int addAccessor(int view, int component_type, int type, size_t count);
    tinygltf::Model model_;
};

// Joint nodes 0..J-1 in the skeleton's order (plus a grouping node when the skeleton has
// several roots), and the skin. Returns the skin index; *out_scene_roots gets the nodes the
// scene must list.
int addSkin(GltfBuilder& b, const Skeleton& skeleton, std::vector<int>& out_scene_roots);
// The skeleton's inverse binds as a MAT4 accessor (last rows made exactly 0, 0, 0, 1).
int addInverseBinds(GltfBuilder& b, const Skeleton& skeleton);

// One glTF animation per clip; joint j's node is node j.
void addAnimations(GltfBuilder& b, const Asset& asset, const ExportOptions& options);

// One mesh and one node per level, chained with MSFT_lod; returns the full-detail node.
int addLodMeshes(GltfBuilder& b, const LodExportData& lods, uint32_t joint_count, int skin,
                 const ExportOptions& options);

// `q` normalized, or `q` itself when it is already unit within float precision (keeps its bits).
Quat unitQuat(const Quat& q) noexcept;

// A copy of `text` that is valid UTF-8 (invalid bytes become '?'), as JSON requires.
std::string utf8Sanitized(const char* text);

}  // namespace mlod::exporter
