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
    setZTurnKeys(a.skeleton, a.clips[0], keys, 2, [keys](uint32_t k) { return kSteppedTubeAngle[k * kHoldCurveKeys / keys]; });
}

}  // namespace mlod::test
