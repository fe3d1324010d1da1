// Reference (full-detail, scalar) pose evaluation and linear blend skinning. Layers
// compare their LoD results against these; none of them allocates.
#pragma once
#include "mlod/core/model.hpp"

namespace mlod {

// Samples every joint of `clip` at `time` seconds: translations and scales lerp,
// rotations slerp on the shortest arc. Times outside [0, duration] wrap when `loop`,
// clamp otherwise; before the first key the first key holds.
void sampleClip(const Clip& clip, uint32_t joint_count, float time, bool loop, Transform* out_locals) noexcept;

// Local joint transforms to model space (parents first).
void localToModel(const Skeleton& skeleton, const Transform* locals, Mat4* out_model) noexcept;

// palette[j] = model[j] * inverse_bind[j].
void skinningPalette(const Skeleton& skeleton, const Mat4* model, Mat4* out_palette) noexcept;

// Linear blend skinning of every vertex; out_normals may be null (normals renormalized).
void skinMesh(const SkinnedMesh& mesh, const Mat4* palette, Vec3* out_positions, Vec3* out_normals) noexcept;

}  // namespace mlod
