// The local transform a removed joint holds (issue 10, docs/skeleton_lod.md).
//
// Fitted (default): per clip, starting from the clip mean below, the rotation and translation
// (scale: the mean's) fitted by weighted least squares against the skinned points the joint
// moves, given the joints removed before it (removal_cost.hpp); kept only where it measures
// better than the mean. computeHeldPose gives the mean; the fit is made with the drop order.
// ClipMean: per clip, the mean of the joint's keys: translation and scale
// averaged, rotation the normalised quaternion mean with every key's sign aligned to the
// first key's (q and -q are one rotation). A joint the clip holds bent stays bent.
// BindPose (the paper's freeze): the bind local implied by the inverse binds,
// invBind(parent) * bindModel(j), so a removed joint's skinning matrix is exactly its kept
// ancestor's and the CPU path can merge its weights onto it.
// The folds of kept children of removed joints compose these held locals.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

enum class SkeletonHold : uint8_t { ClipMean = 0, BindPose = 1, Fitted = 2 };

// A held local per joint, read-only view of storage owned by SkeletonLod.
struct HeldPose {
    const Transform* trs = nullptr;    // per joint
    const Mat4* matrix = nullptr;      // per joint: the held local as a matrix
    const uint8_t* similar = nullptr;  // per joint: 1 when matrix == toMatrix(trs) with a uniform positive scale
};

// True when m = T * R * (s I) with s > 0 (to float precision), returning that as a Transform.
bool asSimilarity(const Mat4& m, Transform& out) noexcept;

// Held locals of every joint over the clips [clips, clips + clip_count) pooled (no clip: the
// bind local from inverse binds, whatever the mode). Each out array has jointCount() entries.
// Cost O(joints * keys). No allocation.
void computeHeldPose(const Skeleton& skeleton, const Clip* clips, uint32_t clip_count, SkeletonHold hold,
                     Transform* out_trs, Mat4* out_matrix, uint8_t* out_similar) noexcept;

}  // namespace mlod
