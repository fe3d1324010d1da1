// A 3-joint tube whose tip (joint 2) holds a different bend about Z in each Curve-hold window of
// its keys (constant within a window; the other joints stay at bind): the rig the Curve hold's
// tests (skeleton layer, character types) fit and check window by window.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "support/generated_rigs.hpp"

namespace mlod::test {

// The tip angle of each window.
constexpr float kSteppedTubeAngle[kHoldCurveKeys] = {0.6f, -0.4f, 0.9f, -0.7f};

inline void makeSteppedTube(Asset& a, uint32_t keys) {
    makeTube(a, 3, 400, 2);
    const uint32_t n = a.skeleton.jointCount();
    Clip& clip = a.clips[0];
    clip.key_count = keys;
    clip.duration = static_cast<float>(keys - 1) / clip.sample_rate;
    clip.keys.resize(static_cast<size_t>(keys) * n);
    for (uint32_t k = 0; k < keys; ++k)
        for (uint32_t j = 0; j < n; ++j) {
            Transform key = a.skeleton.bind_local[j];
            if (j == 2) key.rotation = glm::angleAxis(kSteppedTubeAngle[k * kHoldCurveKeys / keys], Vec3(0.0f, 0.0f, 1.0f));
            clip.keys[static_cast<size_t>(k) * n + j] = key;
        }
}

}  // namespace mlod::test
