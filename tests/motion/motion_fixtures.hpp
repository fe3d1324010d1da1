// Hand-made skeletons and clips for the motion tests (known motion, no file needed).
#pragma once
#include <cmath>
#include <cstring>

#include "mlod/core/model.hpp"

namespace mlod::test {

// A chain of `joints` joints, 1 unit apart along +Y.
inline void makeChain(Asset& a, uint32_t joints) {
    for (uint32_t j = 0; j < joints; ++j) {
        Transform t;
        t.translation = j == 0 ? Vec3(0.0f) : Vec3(0.0f, 1.0f, 0.0f);
        a.skeleton.addJoint(("j" + std::to_string(j)).c_str(), static_cast<int32_t>(j) - 1, t, Mat4(1.0f));
    }
    a.skeleton.rotation_range.assign(joints, Vec3(kPi));
}

// Clip "swing": every joint swings about Z (and a little about X) with its own phase, the
// root walks along +X; `still` makes every key the bind pose instead.
inline Clip& addSwingClip(Asset& a, uint32_t keys, float rate = 30.0f, bool still = false, const char* name = "swing") {
    const uint32_t joints = a.skeleton.jointCount();
    a.clips.emplace_back(a.resource);
    Clip& c = a.clips.back();
    c.name = name;
    c.sample_rate = rate;
    c.key_count = keys;
    c.first_key_time = 0.0f;
    c.duration = keys > 1 ? static_cast<float>(keys - 1) / rate : 0.0f;
    c.keys.resize(static_cast<size_t>(keys) * joints);
    for (uint32_t k = 0; k < keys; ++k)
        for (uint32_t j = 0; j < joints; ++j) {
            Transform t = a.skeleton.bind_local[j];
            if (!still) {
                const float s = static_cast<float>(k) / rate;
                const float z = 0.8f * std::sin(2.0f * s + 0.7f * static_cast<float>(j)) * std::sin(0.9f * s);
                const float x = 0.3f * std::cos(3.1f * s + static_cast<float>(j));
                t.rotation = glm::angleAxis(z, Vec3(0, 0, 1)) * glm::angleAxis(x, Vec3(1, 0, 0));
                if (j == 0) t.translation = Vec3(0.7f * s, 0.05f * std::sin(6.0f * s), 0.0f);
            }
            c.keys[static_cast<size_t>(k) * joints + j] = t;
        }
    return c;
}

inline bool sameBits(const Transform* a, const Transform* b, uint32_t count) {
    return std::memcmp(a, b, sizeof(Transform) * count) == 0;
}

}  // namespace mlod::test
