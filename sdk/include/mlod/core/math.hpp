// Math vocabulary of the C++ core (GLM), plus the few helpers every layer needs.
#pragma once
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace mlod {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Quat = glm::quat;  // glm::quat(w, x, y, z); stored x, y, z, w
using Mat4 = glm::mat4;

// A joint's local transform: scale, then rotate, then translate (glTF's order).
struct Transform {
    Vec3 translation{0.0f};
    Quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    Vec3 scale{1.0f};
};

Mat4 toMatrix(const Transform& t) noexcept;
// Decomposes an affine matrix without shear; rotation is normalized.
Transform fromMatrix(const Mat4& m) noexcept;

inline bool isFinite(float v) noexcept { return v - v == 0.0f; }
inline bool isFinite(const Vec3& v) noexcept { return isFinite(v.x) && isFinite(v.y) && isFinite(v.z); }
inline bool isFinite(const Quat& q) noexcept {
    return isFinite(q.x) && isFinite(q.y) && isFinite(q.z) && isFinite(q.w);
}
bool isFinite(const Mat4& m) noexcept;
inline bool isFinite(const Transform& t) noexcept {
    return isFinite(t.translation) && isFinite(t.rotation) && isFinite(t.scale);
}

}  // namespace mlod
