// Typed, bounds-checked accessor reading: tinygltf leaves byte ranges unchecked, so
// every accessor is checked against its buffer view and buffer before a byte is read.
#include <algorithm>
#include <cstring>

#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

struct View {
    const unsigned char* data = nullptr;  // first element
    size_t count = 0;
    size_t stride = 0;
    int component_type = 0;
    int components = 0;
};

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

int componentsOf(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;  // MAT2/MAT3 carry column padding: never needed here
    }
}

size_t componentBytes(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

Result viewAccessor(const Context& c, int index, int components, const char* what, View& out) {
    const tinygltf::Model& m = c.model;
    if (index < 0 || static_cast<size_t>(index) >= m.accessors.size())
        return fail(c.log, Result::InvalidData, "%s: %s refers to accessor %d, which does not exist", c.path, what,
                    index);
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(index)];
    if (a.sparse.isSparse)
        return fail(c.log, Result::Unsupported, "%s: %s uses sparse accessor %d (sparse accessors are not supported)",
                    c.path, what, index);
    if (componentsOf(a.type) != components)
        return fail(c.log, Result::InvalidData, "%s: %s accessor %d has type %s, expected %d components", c.path,
                    what, index, typeName(a.type), components);
    const size_t component_size = componentBytes(a.componentType);
    if (component_size == 0)
        return fail(c.log, Result::InvalidData, "%s: %s accessor %d has invalid componentType %d", c.path, what,
                    index, a.componentType);
    if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= m.bufferViews.size())
        return fail(c.log, Result::InvalidData, "%s: %s accessor %d has no valid buffer view (%d)", c.path, what,
                    index, a.bufferView);
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(a.bufferView)];
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= m.buffers.size())
        return fail(c.log, Result::InvalidData, "%s: buffer view %d refers to buffer %d, which does not exist",
                    c.path, a.bufferView, bv.buffer);
    const size_t buffer_size = m.buffers[static_cast<size_t>(bv.buffer)].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset)
        return fail(c.log, Result::InvalidData,
                    "%s: buffer view %d (offset %zu, length %zu) lies outside buffer %d (%zu bytes)", c.path,
                    a.bufferView, bv.byteOffset, bv.byteLength, bv.buffer, buffer_size);
    const size_t element = component_size * static_cast<size_t>(components);
    const size_t stride = bv.byteStride ? bv.byteStride : element;
    if (stride < element)
        return fail(c.log, Result::InvalidData, "%s: buffer view %d has byteStride %zu, less than the %zu-byte element",
                    c.path, a.bufferView, stride, element);
    out = View{};
    out.count = a.count;
    out.stride = stride;
    out.component_type = a.componentType;
    out.components = components;
    if (a.count == 0) return Result::Ok;
    // byteOffset + stride * (count - 1) + element <= byteLength, without overflow.
    const size_t len = bv.byteLength;
    const bool fits = a.byteOffset <= len && element <= len - a.byteOffset &&
                      (a.count - 1) <= (len - a.byteOffset - element) / stride;
    if (!fits)
        return fail(c.log, Result::InvalidData,
                    "%s: %s accessor %d (offset %zu, %zu elements of %zu bytes, stride %zu) lies outside buffer view "
                    "%d (%zu bytes)",
                    c.path, what, index, a.byteOffset, a.count, element, stride, a.bufferView, len);
    out.data = m.buffers[static_cast<size_t>(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
    return Result::Ok;
}

template <class T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);  // buffers need not be aligned
    return v;
}

// glTF 2.0 3.11 / KHR_mesh_quantization decoding equations.
float decodeNormalized(int component_type, const unsigned char* p) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<float>(*p) / 255.0f;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return static_cast<float>(load<uint16_t>(p)) / 65535.0f;
        case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(static_cast<float>(load<int8_t>(p)) / 127.0f, -1.0f);
        case TINYGLTF_COMPONENT_TYPE_SHORT: return std::max(static_cast<float>(load<int16_t>(p)) / 32767.0f, -1.0f);
        default: return 0.0f;
    }
}

float decodeInteger(int component_type, const unsigned char* p) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return static_cast<float>(*p);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return static_cast<float>(load<uint16_t>(p));
        case TINYGLTF_COMPONENT_TYPE_BYTE: return static_cast<float>(load<int8_t>(p));
        case TINYGLTF_COMPONENT_TYPE_SHORT: return static_cast<float>(load<int16_t>(p));
        default: return 0.0f;
    }
}

const char* componentTypeName(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "unknown";
    }
}

unsigned encodingOf(int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return kFloat;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? kUnsignedNormalized : kUnsignedInteger;
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_SHORT: return normalized ? kSignedNormalized : kSignedInteger;
        default: return 0u;  // UNSIGNED_INT never holds float data
    }
}

}  // namespace

Result accessorCount(const Context& c, int accessor, const char* what, size_t& count) {
    if (accessor < 0 || static_cast<size_t>(accessor) >= c.model.accessors.size())
        return fail(c.log, Result::InvalidData, "%s: %s refers to accessor %d, which does not exist", c.path, what,
                    accessor);
    count = c.model.accessors[static_cast<size_t>(accessor)].count;
    return Result::Ok;
}

bool isIntegerAccessor(const Context& c, int accessor) {
    if (accessor < 0 || static_cast<size_t>(accessor) >= c.model.accessors.size()) return false;
    const int ct = c.model.accessors[static_cast<size_t>(accessor)].componentType;
    return ct != TINYGLTF_COMPONENT_TYPE_FLOAT && componentBytes(ct) != 0;
}

Result readFloats(const Context& c, int accessor, const FloatFormat& format, const char* what,
                  std::vector<float>& out) {
    View v;
    Result r = viewAccessor(c, accessor, format.components, what, v);
    if (!ok(r)) return r;
    const int ct = v.component_type;
    const bool normalized = c.model.accessors[static_cast<size_t>(accessor)].normalized;
    const unsigned encoding = encodingOf(ct, normalized);
    if ((encoding & format.encodings) == 0) {
        const bool is_integer = encoding != kFloat && encoding != 0u;
        return fail(c.log, Result::InvalidData, "%s: %s accessor %d stores %s%s, not allowed here", c.path, what,
                    accessor, !is_integer ? "" : normalized ? "normalized " : "non-normalized ", componentTypeName(ct));
    }
    const size_t component_size = componentBytes(ct);
    out.resize(v.count * static_cast<size_t>(v.components));
    for (size_t e = 0; e < v.count; ++e)
        for (int k = 0; k < v.components; ++k) {
            const unsigned char* p = v.data + e * v.stride + k * component_size;
            out[e * v.components + k] = encoding == kFloat ? load<float>(p)
                                        : (encoding & kAnyNormalized) ? decodeNormalized(ct, p)
                                                                     : decodeInteger(ct, p);
        }
    return Result::Ok;
}

Result readUints(const Context& c, int accessor, int components, bool allow_uint32, const char* what,
                 std::vector<uint32_t>& out) {
    View v;
    Result r = viewAccessor(c, accessor, components, what, v);
    if (!ok(r)) return r;
    const int ct = v.component_type;
    if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        !(allow_uint32 && ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
        return fail(c.log, Result::InvalidData, "%s: %s accessor %d has componentType %d, not allowed here", c.path,
                    what, accessor, ct);
    const size_t component_size = componentBytes(ct);
    out.resize(v.count * static_cast<size_t>(components));
    for (size_t e = 0; e < v.count; ++e)
        for (int k = 0; k < components; ++k) {
            const unsigned char* p = v.data + e * v.stride + k * component_size;
            out[e * components + k] = component_size == 1   ? *p
                                      : component_size == 2 ? load<uint16_t>(p)
                                                            : load<uint32_t>(p);
        }
    return Result::Ok;
}

}  // namespace mlod::gltf
