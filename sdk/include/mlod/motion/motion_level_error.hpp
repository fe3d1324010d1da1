// The motion layer's LevelError (core/level_error_sampling.hpp): every materialized level of
// a clip's motion LoD, on the full skeleton, skinned against level 0 (the full clip) at the
// clip's keys and midpoints. Also the clip's largest vertex speed, which bounds what a pose
// held by update-rate LoD drifts from the clip per second. An asset without a mesh is
// measured on its joints' model-space positions instead (a BVH skeleton still gets errors).
#pragma once
#include <cstdint>

#include "mlod/core/drift_profile.hpp"
#include "mlod/core/level_error.hpp"
#include "mlod/core/model.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/motion/motion_sampler.hpp"

namespace mlod {

struct MotionLevelErrors {
    explicit MotionLevelErrors(MemoryResource* r = std::pmr::get_default_resource()) : levels(r), velocity_change(r) {}
    Array<LevelError> levels;  // one per lod.levels entry; levels[0] is zero
    float vertex_speed = 0.0f; // units per second of clip time, full detail
    float drift_prefix[kDriftProfileSize] = {};  // full detail's drift profile (core/drift_profile.hpp)
    // Per level (as `levels`), its velocity-change profile (core/drift_profile.hpp): kDriftProfileSize each.
    Array<float> velocity_change;
};

// `lod` must have been built from asset.clips[clip]. Sampled clamped (no wrap), rotations as
// `rotation`. InvalidArgument (logged) when the clip index is out of range or the lod is not
// the clip's. Allocates scratch (three posed copies of the mesh).
Result measureMotionLevelErrors(const Asset& asset, uint32_t clip, const ClipMotionLod& lod, RotationBlend rotation,
                                const Logger& log, MotionLevelErrors& out);
// The same over any `count` levels of the clip; levels[0] is the reference (the full clip).
Result measureMotionKeyErrors(const Asset& asset, uint32_t clip, const MotionKeys* levels, uint32_t count,
                              RotationBlend rotation, const Logger& log, LevelError* out_errors,
                              float* out_vertex_speed, float* out_drift_prefix = nullptr,
                              float* out_velocity_change_prefix = nullptr);  // count profiles

}  // namespace mlod
