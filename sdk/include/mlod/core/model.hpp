// The in-memory character: skeleton, skinned mesh, clips. Importers and the C ABI's
// host-array path fill it; validateAsset() checks every invariant the layers rely on.
#pragma once
#include <cstdint>

#include "mlod/core/containers.hpp"
#include "mlod/core/limits.hpp"
#include "mlod/core/log.hpp"
#include "mlod/core/math.hpp"

namespace mlod {

constexpr uint32_t kMaxInfluences = 8;  // JOINTS_0/1 + WEIGHTS_0/1
constexpr int32_t kNoParent = -1;
constexpr float kPi = 3.14159265358979323846f;
// One CMU BVH unit in metres ((1/0.45) inch): the default unit of BVH files, whose format
// states none (ImportOptions::bvh_unit_metres; centimetre BVH files want 0.01).
constexpr float kCmuBvhUnitMetres = 0.056444f;

// Joints in topological order: parents[j] < j, kNoParent for a root (several roots allowed).
struct Skeleton {
    explicit Skeleton(MemoryResource* r = std::pmr::get_default_resource())
        : names(r), parents(r), bind_local(r), inverse_bind(r), rotation_range(r) {}

    Array<String> names;
    Array<int32_t> parents;
    Array<Transform> bind_local;   // bind pose, local to the parent (roots: in model space)
    Array<Mat4> inverse_bind;      // model space -> joint space at bind
    Array<Vec3> rotation_range;    // per-axis rotation range in radians (pi where unknown)

    uint32_t jointCount() const noexcept { return static_cast<uint32_t>(parents.size()); }
    // Appends one joint; returns its index.
    uint32_t addJoint(const char* name, int32_t parent, const Transform& local, const Mat4& inverse_bind_matrix);
};

// A contiguous run of triangles sharing one material.
struct MaterialRange {
    uint32_t first_triangle = 0;
    uint32_t triangle_count = 0;
    int32_t material = -1;  // index into the source file's materials, -1 for none
};

// Vertices exactly as the file stores them (no welding here; that is the BindGraphMesh's job).
// Influences: kMaxInfluences slots per vertex, sorted by weight (largest first), unused
// slots zero weight and joint 0; weights sum to 1.
struct SkinnedMesh {
    explicit SkinnedMesh(MemoryResource* r = std::pmr::get_default_resource())
        : positions(r), normals(r), uv0(r), joints(r), weights(r), indices(r), materials(r) {}

    Array<Vec3> positions;   // bind shape, model space
    Array<Vec3> normals;     // empty when the source has none
    Array<Vec2> uv0;         // empty when the source has none
    Array<uint16_t> joints;  // vertexCount() * kMaxInfluences
    Array<float> weights;    // vertexCount() * kMaxInfluences
    Array<uint32_t> indices; // triangle list
    Array<MaterialRange> materials;
    uint32_t max_influences = 0;  // largest number of non-zero weights on one vertex

    uint32_t vertexCount() const noexcept { return static_cast<uint32_t>(positions.size()); }
    uint32_t triangleCount() const noexcept { return static_cast<uint32_t>(indices.size() / 3); }
    bool hasNormals() const noexcept { return !normals.empty(); }
    bool hasUv0() const noexcept { return !uv0.empty(); }
    // Resizes every per-vertex array (influence slots zeroed).
    void resizeVertices(uint32_t count, bool with_normals, bool with_uv0);
};

// Per-joint local TRS keys at a uniform rate. Key k is at time
// first_key_time + k / sample_rate; sampling before the first key holds it (glTF's rule).
struct Clip {
    explicit Clip(MemoryResource* r = std::pmr::get_default_resource()) : name(r), keys(r) {}

    String name;
    float duration = 0.0f;       // seconds: the clip plays over [0, duration]
    float sample_rate = 30.0f;   // keys per second
    float first_key_time = 0.0f; // seconds
    uint32_t key_count = 0;
    Array<Transform> keys;       // key-major: keys[k * joint_count + j]

    const Transform& key(uint32_t k, uint32_t joint, uint32_t joint_count) const noexcept {
        return keys[static_cast<size_t>(k) * joint_count + joint];
    }
    float keyTime(uint32_t k) const noexcept { return first_key_time + static_cast<float>(k) / sample_rate; }
};

// What the source file stored, before any processing (reported by `mlod info`).
struct SourceStats {
    uint32_t vertices = 0;
    uint32_t triangles = 0;
    uint32_t mesh_primitives = 0;
    uint32_t rigid_attachments = 0;  // mesh nodes bound with weight 1 to a joint
    uint32_t dropped_morph_targets = 0;
    uint32_t renormalized_vertices = 0;  // vertices whose weights were off by more than 1e-3
    uint32_t materials = 0;  // glTF: the file's materials, textures, images and samplers (kept by mlod bake)
    uint32_t textures = 0;
    uint32_t images = 0;
    uint32_t samplers = 0;
};

struct Asset {
    explicit Asset(MemoryResource* r = std::pmr::get_default_resource())
        : resource(r), source_path(r), skeleton(r), mesh(r), clips(r), material_names(r), source_joint_nodes(r),
          source_joint_named(r), source_mesh_nodes(r) {}
    Asset(const Asset&) = delete;
    Asset& operator=(const Asset&) = delete;

    MemoryResource* resource;
    String source_path;
    Skeleton skeleton;
    SkinnedMesh mesh;
    Array<Clip> clips;
    SourceStats source;
    float unit_metres = 1.0f;  // one length unit in metres: 1 for glTF and host data, the chosen unit for BVH
    // glTF imports only (empty otherwise): the file's material names (MaterialRange::material
    // indexes them), the file's node of each joint, and the mesh nodes `mesh` stands for (the
    // ones merged into it and coarser MSFT_lod levels), so a writer can keep the rest of the
    // file (exportLodGltf with ExportOptions::keep_source, mlod bake). source_joint_named: 1 where
    // the file names the joint's node (an unnamed one is labelled "node<N>" by its index, which
    // another file of the same character need not share: mapJoints).
    Array<String> material_names;
    Array<int32_t> source_joint_nodes;
    Array<uint8_t> source_joint_named;
    Array<int32_t> source_mesh_nodes;

    bool hasMesh() const noexcept { return !mesh.positions.empty(); }
    // Index of the clip named `name`, or -1.
    int32_t findClip(const char* name) const noexcept;
};

// Checks every invariant the layers rely on; logs the first problem with `context`
// (usually the file path) and returns InvalidData (LimitExceeded past one of `limits`).
// Never modifies the asset.
Result validateAsset(const Asset& asset, const char* context, const Logger& log,
                     const InputLimits& limits = InputLimits{});

// Sorts each vertex's influences by weight, merges duplicate joints, zeroes unused
// slots, renormalizes to sum 1 and sets max_influences. Rejects negative or
// non-finite weights and vertices whose weights are all zero. Counts the vertices
// whose sum was off by more than 1e-3 in *renormalized (may be null).
Result normalizeInfluences(SkinnedMesh& mesh, uint32_t joint_count, const char* context,
                           const Logger& log, uint32_t* renormalized);

// Empties every array of the asset (keeps its memory resource): what a failed import leaves.
void clearAsset(Asset& asset);

// Model-space bind matrices of every joint (parents first).
void bindModelMatrices(const Skeleton& skeleton, Mat4* out);

}  // namespace mlod
