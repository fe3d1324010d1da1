// glTF 2.0 writer for LoD'd characters: the asset's skin and every clip, plus one mesh
// per LoD level chained with the MSFT_lod extension (the full-detail node is the
// scene's mesh node; the coarser ones are listed in its extensions.MSFT_lod.ids and
// their switch thresholds in its extras.MSFT_screencoverage, as the extension's spec says).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

constexpr uint32_t kExportInfluences = 4;  // JOINTS_0 / WEIGHTS_0
constexpr int32_t kMaxExportMaterial = 65535;  // materials 0..max are written (placeholders)

// One LoD level: triangles over the shared vertex buffer of LodExportData.
struct LodExportLevel {
    explicit LodExportLevel(MemoryResource* r = std::pmr::get_default_resource()) : indices(r), materials(r) {}

    Array<uint32_t> indices;          // triangle list into LodExportData's vertices
    // One glTF primitive each (tiling the level's triangles); empty: one primitive for all. The
    // writer has no material data: glTF materials 0..max are empty placeholders named material_<i>,
    // so the source indices survive.
    Array<MaterialRange> materials;
    float ratio = 1.0f;               // triangle ratio the level was built for, in (0, 1]
    // MSFT_screencoverage hint: the level is drawn while the character covers more than this
    // fraction of the screen (and less than the previous level's hint); in [0, 1], strictly
    // decreasing from level to level; 0 on the last level means "never culled".
    float screen_coverage = 0.0f;
    // The level's measured pose-space error (LevelError::max_m, metres) when known, written as
    // the node's extras.mlod_max_error_m; negative: unknown (not written).
    float max_error_m = -1.0f;
};

// What the writer needs from the mesh layer: one vertex buffer shared by every level
// (skinned with 4 influences, as glTF's JOINTS_0/WEIGHTS_0 hold) and the levels, finest first.
struct LodExportData {
    explicit LodExportData(MemoryResource* r = std::pmr::get_default_resource())
        : positions(r), normals(r), uv0(r), joints(r), weights(r), levels(r) {}

    Array<Vec3> positions;   // bind shape, model space
    Array<Vec3> normals;     // empty, or one unit vector per vertex (within 1e-3; written renormalized)
    Array<Vec2> uv0;         // empty, or one per vertex
    Array<uint16_t> joints;  // vertexCount() * kExportInfluences; a joint named twice must not weigh twice
    Array<float> weights;    // vertexCount() * kExportInfluences, each vertex summing to 1 (within 1e-4;
                             // written renormalized)
    Array<LodExportLevel> levels;

    uint32_t vertexCount() const noexcept { return static_cast<uint32_t>(positions.size()); }
};

// Fills the shared vertex buffer of `out` from `mesh` (levels untouched): keeps each vertex's
// 4 largest influences and renormalizes them, renormalizes normals (a zero normal becomes +Y).
// Returns how many vertices lost an influence to the 4-slot limit.
uint32_t fillExportVertices(const SkinnedMesh& mesh, LodExportData& out);

// Scales one vertex's 4 weights to sum 1, the rounding put on the largest (nothing when all zero).
void normalizeExportWeights(float* weights4) noexcept;

struct ExportOptions {
    bool write_normals = true;   // when the data has them
    bool write_uv0 = true;       // when the data has them
    bool write_clips = true;     // every clip as a glTF animation
    // Drop a joint's translation/rotation/scale channel when every key equals its bind_local
    // exactly (a player then keeps the node's bind value); a clip keeps at least one channel.
    bool omit_constant_channels = true;
    bool pretty_json = false;    // .gltf only
    // Path of the glTF file `asset` was imported from (loadAsset/importGltf with default
    // options), or null. When set, the output keeps that file: its nodes (same indices, the
    // merged mesh nodes without their mesh), materials, textures, images, samplers, cameras,
    // animations, scenes and the extensions and extras of all of them, and replaces only the
    // meshes the asset's mesh stands for by the LoD chain (docs/export.md says what is kept,
    // remapped and dropped; each drop is logged as a warning). write_clips and
    // omit_constant_channels do not apply: the file's own animations are kept.
    const char* keep_source = nullptr;
};

// The camera bake assumes when it turns measured errors into MSFT_screencoverage hints.
struct CoverageCamera {
    float viewport_width = 1920.0f;   // pixels
    float viewport_height = 1080.0f;  // pixels
    float pixel_tolerance = 1.0f;     // the screen-error controller's default (docs/lod_control.md)
};

// The screen coverage (projected bounding-sphere disc area / viewport area, small-angle
// pinhole) at which a level with measured error `error_m` projects to the camera's pixel
// tolerance, for a character of bounding radius `radius_m`: pi (r T / e)^2 / (W H). The field
// of view cancels. Clamped to [0, 1]; 1 when error_m <= 0 (the level is exact).
float screenCoverageForError(float error_m, float radius_m, const CoverageCamera& camera) noexcept;

// Writes `path` as binary glTF (.glb, or .vrm: a VRM avatar is a GLB) or as .gltf plus a .bin
// beside it (same base name, each character outside [A-Za-z0-9._-] made '_'), chosen by the
// extension (case-insensitive). Files are written under a temporary name (path + ".partial")
// and renamed into place, so a failure never leaves a partial file. Checks `lods` first: InvalidArgument with a
// message on bad data (no level, an index past the vertices, weights not summing to 1, a
// joint past the skeleton, non-finite values, bad ratios or hints); IoError naming the path
// when the file cannot be written (a partly written file is removed). Deterministic.
Result exportLodGltf(const char* path, const Asset& asset, const LodExportData& lods, const ExportOptions& options,
                     const Logger& log);

// The checks exportLodGltf makes before writing, on their own (`context` names the data in messages).
Result validateLodExportData(const LodExportData& lods, uint32_t joint_count, const char* context, const Logger& log);

}  // namespace mlod
