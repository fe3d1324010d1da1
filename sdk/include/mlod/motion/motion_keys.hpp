// One motion level materialized as a compact contiguous key array: the kept keys of
// the level (key-major, each key all joints) and where each sits on the source clip.
// Sampling reads two neighbouring rows, so a character touches 2 x joints x 40 bytes.
#pragma once
#include <cstdint>

#include "mlod/motion/motion_tree.hpp"

namespace mlod {

constexpr uint32_t kNotATreeLevel = 0xffffffffu;

struct MotionKeys {
    explicit MotionKeys(MemoryResource* r = std::pmr::get_default_resource()) : positions(r), keys(r) {}

    uint32_t joint_count = 0;
    uint32_t level = kNotATreeLevel;  // the tree level these keys are (kNotATreeLevel: uniform resampling)
    float first_key_time = 0.0f;      // the source clip's timing
    float sample_rate = 30.0f;
    float duration = 0.0f;
    Array<float> positions;  // per kept key, in source key units (source key k sits at k); increasing
    Array<Transform> keys;   // key-major: keys[i * joint_count + j]

    uint32_t keyCount() const noexcept { return static_cast<uint32_t>(positions.size()); }
    const Transform* row(uint32_t i) const noexcept { return keys.data() + static_cast<size_t>(i) * joint_count; }
};

// The kept keys of `level` of `tree` (built from `clip`), copied bit for bit from the clip.
// InvalidArgument (logged) when the level is out of range or the clip is not the tree's.
Result buildLevelKeys(const MotionTree& tree, const Clip& clip, uint32_t level, const Logger& log, MotionKeys& out);

// The baseline the tree competes with (gltfpack -af, or keeping every k-th key): the clip
// resampled at `key_count` evenly spaced times from its first to its last key (at least
// 2, or 1 for a one-key clip), each sampled from the source as the motion sampler does.
// InvalidArgument (logged) when key_count is 0 or above the clip's key count.
Result buildUniformKeys(const Clip& clip, uint32_t joint_count, uint32_t key_count, const Logger& log,
                        MotionKeys& out);

}  // namespace mlod
