// Reference (full-detail, scalar) pose evaluation and linear blend skinning. Layers
// compare their LoD results against these; none of them allocates.
#pragma once
#include "mlod/core/model.hpp"

namespace mlod {

// Where sampleClip reads `time`: between key k0 and k0 + 1 at fraction f in [0, 1); f == 0 means
// key k0 itself (on a key, before the first or past the last). Looping wraps time into
// [0, duration) when the duration is positive; a position within 4 float epsilons of a whole
// key snaps to it, so clip.keyTime(k) lands on key k. LoD samplers use it to stay bit-equal.
struct ClipSamplePoint {
    uint32_t k0 = 0;
    float f = 0.0f;
};
ClipSamplePoint clipSamplePoint(const Clip& clip, float time, bool loop) noexcept;

// Samples every joint of `clip` at `time` seconds: translations and scales lerp,
// rotations slerp on the shortest arc; at a key (f == 0) the key is copied exactly.
// Times wrap into [0, duration) when `loop`, clamp otherwise; before the first key the first key holds.
void sampleClip(const Clip& clip, uint32_t joint_count, float time, bool loop, Transform* out_locals) noexcept;

// Local joint transforms to model space (parents first).
void localToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) noexcept;

// palette[j] = model[j] * inverse_bind[j].
void skinningPalette(const Skeleton& skeleton, const Mat4* model, Mat4* out_palette) noexcept;

// Linear blend skinning of every vertex; out_normals may be null (normals renormalized).
void skinMesh(const SkinnedMesh& mesh, const Mat4* palette, Vec3* out_positions, Vec3* out_normals) noexcept;

}  // namespace mlod
