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

// Local joint transforms to model space (parents first). Four joints at a time: their
// local matrices are built in SoA lanes and each is multiplied by its parent's model
// matrix as an affine product (simd/pose_lanes.hpp): equal to toMatrix and glm's product
// one joint at a time but for the sign of zero entries (glm adds the zero terms of the
// matrices' w rows, which can turn -0 into +0).
void localToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) noexcept;

// out[i] = toMatrix(*t[i]) for four transforms, computed in lanes of four (one vector
// operation per step on SSE2 / NEON; no intrinsics: the compiler vectorizes the lane loops).
void toMatrices4(const Transform* const t[4], Mat4 out[4]) noexcept;

// a * b with glm's operation order (the same bits as operator*), on 4-float columns.
Mat4 mul4(const Mat4& a, const Mat4& b) noexcept;

// palette[j] = model[j] * inverse_bind[j], mul4's bits, on the best ISA the CPU has
// (sdk/src/simd/pose: AVX-512, AVX2 or the baseline; the same bits on each).
void skinningPalette(const Skeleton& skeleton, const Mat4* model, Mat4* out_palette) noexcept;

// The reference linear-blend skinning of vertex `v`: the weighted sum of its influences'
// palette matrices (influences sorted, largest first: the first zero weight ends them)
// applied to its bind position and, when out_normal is not null, to its bind normal: the
// blended normal as is, or with unit_normal divided by its length (a normal the blend
// collapses to zero length keeps its bind direction). Every CPU path and SIMD kernel is
// tested against this one loop (docs/skinning.md: blended by default, unit on request).
void skinVertex(const SkinnedMesh& mesh, uint32_t v, const Mat4* palette, Vec3* out_position, Vec3* out_normal,
                bool unit_normal = true) noexcept;

// skinVertex (unit normals) over every vertex; out_normals may be null (or ignored when the
// mesh has none).
void skinMesh(const SkinnedMesh& mesh, const Mat4* palette, Vec3* out_positions, Vec3* out_normals) noexcept;

}  // namespace mlod
