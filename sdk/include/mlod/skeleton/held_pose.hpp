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
// Curve: the fitted hold made per window of the clip: kHoldCurveKeys equal parts of its keys,
// each fitted over the sampled keys in it, taken per joint where it measures better than the
// constant fit (a step curve; the all-clips order keeps one constant, a phase is a clip's own).
// A reduced skeleton is extracted per (level, window); the pose path is unchanged.
// The folds of kept children of removed joints compose these held locals.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

enum class SkeletonHold : uint8_t { ClipMean = 0, BindPose = 1, Fitted = 2, Curve = 3 };
constexpr uint32_t kSkeletonHoldCount = 4;  // values of SkeletonHold

// Windows (keys) of a Curve hold per clip; every other hold has 1. A type-level limit: per order
// (clips + 1) and joint at most this many held locals (Fox: 4 orders x 24 joints x 4 x 105 B = 39 KiB).
constexpr uint32_t kHoldCurveKeys = 4;
// A clip with fewer than kHoldCurveKeys * this many keys keeps one constant in every window: the
// level errors are measured at keys, so a window must hold several of them (a 2-key clip's middle
// windows would hold none, and its held pose between the keys would be unmeasured).
constexpr uint32_t kMinKeysPerHoldWindow = 4;

// The window of `clip` that `time` falls in, of `windows` equal parts of its keys: key k is in
// window floor(k * windows / key_count) (integer arithmetic at a key, to 1e-3 of a key; between keys
// the same rule on the key position). Times wrap into [0, duration) when `loop`, clamp otherwise;
// NaN, a clip without keys and windows <= 1 give 0. O(1).
uint32_t holdWindow(const Clip& clip, float time, bool loop, uint32_t windows) noexcept;
// The same from a clip's timing alone (a character type keeps no keys of removed joints).
uint32_t holdWindow(float first_key_time, float sample_rate, uint32_t key_count, float duration, float time, bool loop,
                    uint32_t windows) noexcept;

// A held local per joint, read-only view of storage owned by SkeletonLod.
struct HeldPose {
    const Transform* trs = nullptr;    // per joint
    const Mat4* matrix = nullptr;      // per joint: the held local as a matrix
    const uint8_t* similar = nullptr;  // per joint: 1 when matrix == toMatrix(trs) with a uniform positive scale
    const uint8_t* varies = nullptr;   // per joint, or null (no Curve): 1 when the hold differs between windows
};

// True when m = T * R * (s I) with s > 0 (to float precision), returning that as a Transform.
bool asSimilarity(const Mat4& m, Transform& out) noexcept;

// Held locals of every joint over the clips [clips, clips + clip_count) pooled (no clip: the
// bind local from inverse binds, whatever the mode). Each out array has jointCount() entries.
// Cost O(joints * keys). No allocation.
void computeHeldPose(const Skeleton& skeleton, const Clip* clips, uint32_t clip_count, SkeletonHold hold,
                     Transform* out_trs, Mat4* out_matrix, uint8_t* out_similar) noexcept;

}  // namespace mlod
