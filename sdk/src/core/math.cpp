#include "mlod/core/math.hpp"

namespace mlod {

Mat4 toMatrix(const Transform& t) noexcept {
    Mat4 m = glm::mat4_cast(t.rotation);
    m[0] *= t.scale.x;
    m[1] *= t.scale.y;
    m[2] *= t.scale.z;
    m[3] = Vec4(t.translation, 1.0f);
    return m;
}

Transform fromMatrix(const Mat4& m) noexcept {
    Transform t;
    t.translation = Vec3(m[3]);
    Vec3 c0(m[0]), c1(m[1]), c2(m[2]);
    t.scale = Vec3(glm::length(c0), glm::length(c1), glm::length(c2));
    if (glm::dot(glm::cross(c0, c1), c2) < 0.0f) t.scale.x = -t.scale.x;  // mirrored basis
    Vec3 r0 = t.scale.x != 0.0f ? c0 / t.scale.x : Vec3(0.0f);
    Vec3 r1 = t.scale.y != 0.0f ? c1 / t.scale.y : Vec3(0.0f);
    Vec3 r2 = t.scale.z != 0.0f ? c2 / t.scale.z : Vec3(0.0f);
    // One axis scaled to zero (a common way to hide a part): rebuild it from the other two, so the
    // rotation stays orthonormal and toMatrix(fromMatrix(m)) == m. Two or more: fall back to the identity.
    if (t.scale.x == 0.0f && t.scale.y != 0.0f && t.scale.z != 0.0f) r0 = glm::cross(r1, r2);
    else if (t.scale.y == 0.0f && t.scale.x != 0.0f && t.scale.z != 0.0f) r1 = glm::cross(r2, r0);
    else if (t.scale.z == 0.0f && t.scale.x != 0.0f && t.scale.y != 0.0f) r2 = glm::cross(r0, r1);
    if (r0 == Vec3(0.0f) || r1 == Vec3(0.0f) || r2 == Vec3(0.0f)) {
        r0 = Vec3(1, 0, 0);
        r1 = Vec3(0, 1, 0);
        r2 = Vec3(0, 0, 1);
    }
    glm::mat3 r(r0, r1, r2);
    t.rotation = glm::normalize(glm::quat_cast(r));
    return t;
}

bool isFinite(const Mat4& m) noexcept {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!isFinite(m[c][r])) return false;
    return true;
}

}  // namespace mlod
