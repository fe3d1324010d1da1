// The motion layer's frame distance (ALGORITHMS.md 1.2 over one frame step), read from
// the skeleton layer's per-key Euler table (skeleton/joint_energy.hpp), plus the one
// thing the motion layer adds: how far a key lies from the line between two others, in
// the same energy units. Internal to the motion module.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/joint_energy.hpp"

namespace mlod::motion_detail {

class FrameDistance {
public:
    explicit FrameDistance(MemoryResource* r) : table_(r), points_(r) {}

    // InvalidArgument (logged, naming the clip) when the clip does not match the skeleton.
    Result build(const Skeleton& skeleton, const Clip& clip, const Logger& log) {
        return buildClipEulerTable(skeleton, clip, log, table_);
    }

    uint32_t jointCount() const noexcept { return table_.joint_count; }
    uint32_t keyCount() const noexcept { return table_.key_count; }

    // Energy to move joint j (or every joint) from key a to key b.
    float jointStep(uint32_t joint, uint32_t a, uint32_t b) const noexcept { return jointStepEnergy(table_, joint, a, b); }
    float frameStep(uint32_t a, uint32_t b) const noexcept { return keyStepEnergy(table_, a, b); }

    // depth_weight . |E(k) - lerp(E(p), E(n))| at k's place between p and n: one joint, or all.
    float jointDeviation(uint32_t joint, uint32_t p, uint32_t k, uint32_t n) const noexcept;
    float frameDeviation(uint32_t p, uint32_t k, uint32_t n) const noexcept;

    // Model-space points of every key (MergeCost::ModelSpace): for each joint, the points
    // at `distance` along its local X, Y and Z axes, through the full skeleton.
    void buildModelPoints(const Skeleton& skeleton, const Clip& clip, float distance);
    // The per-track variant: each joint's points in its parent's frame (its own local
    // transform only, which is all a per-track key decides), at the joint's lever arm: the
    // larger of `distance` and the farthest bind-pose descendant.
    void buildLocalPoints(const Skeleton& skeleton, const Clip& clip, float distance);
    // Largest distance of a point of joint j (or of any joint) at key k from the straight
    // line between its places at keys p and n.
    float jointPointDeviation(uint32_t joint, uint32_t p, uint32_t k, uint32_t n) const noexcept;
    float framePointDeviation(uint32_t p, uint32_t k, uint32_t n) const noexcept;

private:
    const Vec3* points(uint32_t key, uint32_t joint) const noexcept {
        return points_.data() + (static_cast<size_t>(key) * table_.joint_count + joint) * 3;
    }
    ClipEulerTable table_;
    Array<Vec3> points_;  // [(key * joints + joint) * 3 + axis]
};

}  // namespace mlod::motion_detail
