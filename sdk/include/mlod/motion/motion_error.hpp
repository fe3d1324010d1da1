// Error of a motion level as animation compression measures it (ACL's virtual vertices):
// for every joint, points at a fixed distance along its local X, Y and Z axes are carried
// to model space through the full skeleton (core/pose.hpp localToModel) by the reduced
// motion and by the original; the error is how far they land apart, in the skeleton's
// units. Sampled at every source key and every midpoint between two source keys.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/motion/motion_sampler.hpp"

namespace mlod {

constexpr float kVirtualVertexMetres = 0.03f;  // ACL's default shell distance

struct MotionErrorOptions {
    float virtual_vertex_distance = kVirtualVertexMetres;  // in the skeleton's units
    RotationBlend rotation = RotationBlend::Slerp;          // how both sides are sampled
};

// Over every (sample, joint): the largest of the joint's three virtual-vertex errors.
struct MotionError {
    float max_error = 0.0f;
    float mean_error = 0.0f;
    float p99_error = 0.0f;  // nearest rank: the value at index floor(0.99 * (count - 1)) of the sorted errors
    uint32_t samples = 0;    // sampled times (2 * source keys - 1)
};

// Something that poses every joint at a time (per-track keys, update-rate playback...).
struct PoseSource {
    Result (*sample)(void* user, float time, Transform* out, uint32_t out_count) = nullptr;
    void* user = nullptr;  // may be mutated by sample (a cursor)
};

// One length unit of the asset in metres (Asset::unit_metres): 1 for glTF, the importer's
// ImportOptions::bvh_unit_metres for BVH (kCmuBvhUnitMetres unless the caller says otherwise).
float assetUnitMetres(const Asset& asset) noexcept;

// `reference` is the full clip (tree level 0); `candidate` a reduced level of it, or any
// pose source. Both are sampled clamped (no wrap). InvalidArgument (logged) when the two
// do not describe the same skeleton and timing, or the distance is not positive.
// Allocates scratch for the poses and the error list.
Result measureMotionError(const Skeleton& skeleton, const MotionKeys& reference, const MotionKeys& candidate,
                          const MotionErrorOptions& options, const Logger& log, MotionError& out);
Result measurePoseError(const Skeleton& skeleton, const MotionKeys& reference, const PoseSource& candidate,
                        const MotionErrorOptions& options, const Logger& log, MotionError& out);

}  // namespace mlod
