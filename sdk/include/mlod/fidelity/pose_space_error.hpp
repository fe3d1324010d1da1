// Pose-space error of a candidate character against the original over a clip
// (ALGORITHMS.md 6): at each sampled frame both are posed and skinned, and the symmetric
// surface distance between the two posed meshes is taken. RMS and max (Hausdorff) are
// reported in the asset's units and relative to the diagonal of the original's bind-shape
// bounding box.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/fidelity/surface_distance.hpp"

namespace mlod {

// Fills a character's skinning palette at one frame. `original_model` holds the original's
// model-space joint matrices at that frame (posed by the clip), so a candidate on another
// skeleton can follow them (JointNameMap, a reduced palette); `time` lets a candidate with
// its own motion (a motion LoD) sample it. Must write `palette_size` matrices.
struct PaletteSource {
    void (*fn)(const void* user, float time, const Mat4* original_model, Mat4* out_palette) = nullptr;
    const void* user = nullptr;
    uint32_t palette_size = 0;  // number of matrices written; the mesh's joint indices must stay below it
};

// A skeleton and a skinned mesh (its own vertex and index buffers), posed by the clip on its
// own skeleton unless `palette` is set.
struct Character {
    const Skeleton* skeleton = nullptr;  // may be null when `palette` is set
    const SkinnedMesh* mesh = nullptr;
    PaletteSource palette;
};

struct PoseSpaceOptions {
    uint32_t max_frames = 24;  // keys used: all when the clip has at most this many, else evenly spaced; 0: all
    SamplingOptions sampling;
};

struct PoseSpaceError {
    uint32_t frames = 0;
    uint32_t original_triangles = 0;
    uint32_t candidate_triangles = 0;
    double diag = 0.0;  // diagonal of the original's bind-shape bounding box (vertex positions as stored)
    // Diagonal of the original skinned at its rest pose (Skeleton::bind_local). Equals `diag` unless
    // the inverse binds carry a scale (RobotExpressive stores its bind shape at about 1/72 of the
    // skinned size): then `rms / rest_diag` is the size-relative error a viewer sees.
    double rest_diag = 0.0;
    double rms = 0.0;   // over every sample of every frame, both directions
    double max = 0.0;   // largest Hausdorff distance of any frame
    double rms_rel = 0.0;  // rms / diag (0 when diag is 0)
    double max_rel = 0.0;
    uint32_t worst_frame = 0;    // index (into the sampled frames) of the largest max
    float worst_frame_time = 0.0f;
};

// Key index of sampled frame i of `frames` out of a clip with `key_count` keys (evenly spaced, both ends kept).
uint32_t sampledKey(uint32_t i, uint32_t frames, uint32_t key_count) noexcept;
// Number of frames measured for a clip of `key_count` keys (1 for a null clip: the bind pose).
uint32_t sampledFrameCount(uint32_t key_count, uint32_t max_frames) noexcept;

// `clip` drives the original's skeleton (null: the bind pose only, one frame). A candidate
// without a palette source is posed by the same clip on its own skeleton, which must then
// have the clip's joint count. Bad input (null pointers, mismatched sizes, indices or joints
// out of range, non-finite positions, a clip whose keys do not match its skeleton) returns
// InvalidArgument with a message naming the character; `out` is set only on success.
Result poseSpaceError(const Character& original, const Character& candidate, const Clip* clip,
                      const PoseSpaceOptions& options, const Logger& log, PoseSpaceError& out);

}  // namespace mlod
