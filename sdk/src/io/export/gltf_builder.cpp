#include "io/export/gltf_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace mlod::exporter {

GltfBuilder::GltfBuilder() {
    model_.asset.version = "2.0";
    model_.asset.generator = "mlod";
    model_.buffers.emplace_back();
}

int GltfBuilder::addView(const void* bytes, size_t size, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) & ~size_t(3), 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const unsigned char* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + size);
    model_.bufferViews.push_back(std::move(view));
    return static_cast<int>(model_.bufferViews.size() - 1);
}

int GltfBuilder::addAccessor(int view, int component_type, int type, size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = 0;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    model_.accessors.push_back(std::move(a));
    return static_cast<int>(model_.accessors.size() - 1);
}

int GltfBuilder::addVec3(const Vec3* values, size_t count, int target, bool with_min_max) {
    const int view = addView(values, count * sizeof(Vec3), target);
    const int a = addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count);
    if (with_min_max && count > 0) {
        Vec3 lo = values[0], hi = values[0];
        for (size_t i = 1; i < count; ++i) {
            lo = glm::min(lo, values[i]);
            hi = glm::max(hi, values[i]);
        }
        model_.accessors[a].minValues = {lo.x, lo.y, lo.z};
        model_.accessors[a].maxValues = {hi.x, hi.y, hi.z};
    }
    return a;
}

int GltfBuilder::addVec2(const Vec2* values, size_t count, int target) {
    const int view = addView(values, count * sizeof(Vec2), target);
    return addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, count);
}

int GltfBuilder::addVec4(const float* values, size_t count, int target) {
    const int view = addView(values, count * 4 * sizeof(float), target);
    return addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, count);
}

int GltfBuilder::addQuats(const Quat* values, size_t count) {
    std::vector<float> xyzw(count * 4);
    for (size_t i = 0; i < count; ++i) {
        xyzw[i * 4 + 0] = values[i].x;
        xyzw[i * 4 + 1] = values[i].y;
        xyzw[i * 4 + 2] = values[i].z;
        xyzw[i * 4 + 3] = values[i].w;
    }
    return addVec4(xyzw.data(), count, 0);
}

int GltfBuilder::addMat4(const Mat4* values, size_t count) {
    // glm is column-major like glTF, so the 16 floats copy as they are.
    const int view = addView(values, count * sizeof(Mat4), 0);
    return addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, count);
}

int GltfBuilder::addScalars(const float* values, size_t count, bool with_min_max) {
    const int view = addView(values, count * sizeof(float), 0);
    const int a = addAccessor(view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, count);
    if (with_min_max && count > 0) {
        const auto mm = std::minmax_element(values, values + count);
        model_.accessors[a].minValues = {*mm.first};
        model_.accessors[a].maxValues = {*mm.second};
    }
    return a;
}

int GltfBuilder::addJoints(const uint16_t* joints, size_t count, bool as_bytes) {
    int view;
    if (as_bytes) {
        std::vector<uint8_t> narrow(joints, joints + count * 4);
        view = addView(narrow.data(), narrow.size(), TINYGLTF_TARGET_ARRAY_BUFFER);
    } else {
        view = addView(joints, count * 4 * sizeof(uint16_t), TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    return addAccessor(view, as_bytes ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE : TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_TYPE_VEC4, count);
}

int GltfBuilder::addIndices(const uint32_t* indices, size_t count) {
    const int view = addView(indices, count * sizeof(uint32_t), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    return addAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, count);
}

Quat unitQuat(const Quat& q) noexcept {
    const float len2 = glm::dot(q, q);
    if (std::fabs(len2 - 1.0f) <= 1e-6f) return q;
    return len2 > 0.0f ? q * (1.0f / std::sqrt(len2)) : Quat(1.0f, 0.0f, 0.0f, 0.0f);
}

std::string utf8Sanitized(const char* text) {
    std::string out;
    const unsigned char* s = reinterpret_cast<const unsigned char*>(text ? text : "");
    while (*s) {
        const unsigned char c = *s;
        size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool valid = len > 0;
        for (size_t k = 1; valid && k < len; ++k) valid = (s[k] & 0xC0) == 0x80;
        // Overlong forms, UTF-16 surrogates and code points past U+10FFFF are invalid too.
        if (valid && len == 2) valid = c >= 0xC2;
        if (valid && len == 3) valid = !(c == 0xE0 && s[1] < 0xA0) && !(c == 0xED && s[1] >= 0xA0);
        if (valid && len == 4) valid = c <= 0xF4 && !(c == 0xF0 && s[1] < 0x90) && !(c == 0xF4 && s[1] >= 0x90);
        if (!valid) {
            out.push_back('?');
            ++s;
            continue;
        }
        out.append(reinterpret_cast<const char*>(s), len);
        s += len;
    }
    return out;
}

}  // namespace mlod::exporter
