// Joint energy (ALGORITHMS.md 1.2, paper 4.1.2) and the per-key Euler table the
// motion layer reuses for keyframe distances (ALGORITHMS.md 3).
//
//   E(j, clip) = depth_weight(j) * sum_axes sum_keys |R_a(b+1) - R_a(b)| / range_a(j)
//
// R_a are the joint's local XYZ Euler angles (core/euler.hpp), unwrapped key to key so a
// step through +-pi counts as a small step. This is the total variation: a joint that
// swings and comes back has energy > 0 (the paper's |sum| telescopes to zero; a typo).
// depth_weight(j) = (h - depth(j)) / h with h the deepest joint's depth; when h == 0
// (every joint is a root) there is no hierarchy to discount and every weight is 1.
//
// Stable API (the motion layer builds on it): buildClipEulerTable once per clip at load,
// then keyStepEnergy / jointStepEnergy are pure reads: no allocation, thread-safe.
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/labeling.hpp"

namespace mlod {

// out[j] = (h - depth[j]) / h, or 1 for every joint when h == 0.
void computeDepthWeights(const SkeletonStats& stats, float* out) noexcept;

// Every key of one clip as unwrapped Euler angles already divided by the joint's
// rotation range, so an energy is a depth-weighted L1 distance between two rows.
struct ClipEulerTable {
    explicit ClipEulerTable(MemoryResource* r = std::pmr::get_default_resource())
        : scaled_angles(r), depth_weight(r) {}

    uint32_t joint_count = 0;
    uint32_t key_count = 0;
    Array<Vec3> scaled_angles;  // key-major: [k * joint_count + j] = R(k, j) / range(j), unwrapped over k
    Array<float> depth_weight;  // per joint

    const Vec3* key(uint32_t k) const noexcept { return scaled_angles.data() + static_cast<size_t>(k) * joint_count; }
};

// Builds the table of `clip` for `skeleton`. InvalidArgument (message names the clip)
// when the clip's key array does not match key_count * jointCount(). Allocates (load time).
Result buildClipEulerTable(const Skeleton& skeleton, const Clip& clip, const Logger& log, ClipEulerTable& out);

// Energy to move joint `joint` from key `key_a` to key `key_b` (any two keys, in either
// order): depth_weight * sum_axes |R_a(b) - R_a(a)| / range_a. Adjacent keys give one
// frame step of the sum above. Keys and joint must be in range (not checked).
float jointStepEnergy(const ClipEulerTable& table, uint32_t joint, uint32_t key_a, uint32_t key_b) noexcept;

// The same summed over every joint: the distance between two keyframes of the clip.
float keyStepEnergy(const ClipEulerTable& table, uint32_t key_a, uint32_t key_b) noexcept;

// E(j, clip) for every joint (total variation over consecutive keys); out has joint_count entries.
void clipJointEnergies(const ClipEulerTable& table, float* out) noexcept;

// Energies of an asset: one vector per clip plus their per-joint maximum.
struct JointEnergies {
    explicit JointEnergies(MemoryResource* r = std::pmr::get_default_resource()) : per_clip(r), max_over_clips(r) {}

    uint32_t joint_count = 0;
    uint32_t clip_count = 0;
    Array<float> per_clip;        // clip-major: [c * joint_count + j]
    Array<float> max_over_clips;  // per joint; all zero when the asset has no clips

    const float* clip(uint32_t c) const noexcept { return per_clip.data() + static_cast<size_t>(c) * joint_count; }
};

// Computes every clip's energies. An asset without clips gets zero energies and a
// warning through `log` (not an error: the skeleton can still be reduced). Fails only on
// a malformed clip (see buildClipEulerTable). Allocates (load time).
Result computeJointEnergies(const Asset& asset, const Logger& log, JointEnergies& out);

}  // namespace mlod
