// BVH motion capture to an Asset: a skeleton (no mesh) and one clip named after the file.
//
// Conventions (BVH leaves them to the reader):
// - bind_local: translation = OFFSET, identity rotation, unit scale. No unit conversion:
//   lengths stay in file units, and Asset::unit_metres says what one is (ImportOptions).
// - A key's rotation composes the joint's rotation channels in file order,
//   R = R_first * R_second * R_third (column vectors), angles in degrees.
// - A key's translation is the position channels' values as they are, replacing OFFSET
//   (not added to it: exporters write the full local translation there; the CMU roots
//   have OFFSET 0, so both readings agree on them). Joints without position channels keep OFFSET.
// - Key k is at k * FrameTime, so duration = (Frames - 1) * FrameTime: the last key ends
//   the clip. MANIFEST.json lists Frames * FrameTime, which counts one frame time past it.
// - End Sites are not joints (they carry no channels); they are only counted.
#include <cstdio>
#include <vector>

#include "core/file_bytes.hpp"
#include "io/bvh/bvh_document.hpp"
#include "io/bvh/bvh_text.hpp"
#include "mlod/io/import.hpp"

namespace mlod {
namespace {

// The file name without directories and extension ("131_01" for ".../131_01.bvh").
String fileStem(const char* path, MemoryResource* resource) {
    const char* name = path;
    for (const char* p = path; *p; ++p)
        if (*p == '/' || *p == '\\') name = p + 1;
    const char* dot = nullptr;
    for (const char* p = name; *p; ++p)
        if (*p == '.') dot = p;
    return String(name, dot && dot != name ? dot : name + std::char_traits<char>::length(name), resource);
}

Quat axisRotation(bvh::Channel c, float degrees) {
    const float radians = glm::radians(degrees);
    switch (c) {
        case bvh::Channel::XRotation: return glm::angleAxis(radians, Vec3(1, 0, 0));
        case bvh::Channel::YRotation: return glm::angleAxis(radians, Vec3(0, 1, 0));
        default: return glm::angleAxis(radians, Vec3(0, 0, 1));
    }
}

Transform keyFromChannels(const bvh::Joint& joint, const float* values) {
    Transform t;
    t.translation = joint.offset;
    for (uint32_t i = 0; i < joint.channel_count; ++i) {
        const float v = values[joint.first_value + i];
        switch (joint.channels[i]) {
            case bvh::Channel::XPosition: t.translation.x = v; break;
            case bvh::Channel::YPosition: t.translation.y = v; break;
            case bvh::Channel::ZPosition: t.translation.z = v; break;
            default: t.rotation = t.rotation * axisRotation(joint.channels[i], v); break;
        }
    }
    t.rotation = glm::normalize(t.rotation);
    return t;
}

void fillAsset(const bvh::Document& doc, const char* path, float unit_metres, Asset& out) {
    Skeleton& skeleton = out.skeleton;
    for (const bvh::Joint& j : doc.joints) {
        Transform local;
        local.translation = j.offset;
        skeleton.addJoint(j.name.c_str(), j.parent, local, Mat4(1.0f));
    }
    bindModelMatrices(skeleton, skeleton.inverse_bind.data());
    for (Mat4& m : skeleton.inverse_bind) m = glm::inverse(m);

    const uint32_t n = skeleton.jointCount();
    Clip clip(out.resource);
    clip.name = fileStem(path, out.resource);
    clip.key_count = doc.frame_count;
    clip.sample_rate = static_cast<float>(1.0 / doc.frame_time);
    clip.first_key_time = 0.0f;
    clip.duration = static_cast<float>(static_cast<double>(doc.frame_count - 1) * doc.frame_time);
    clip.keys.resize(static_cast<size_t>(doc.frame_count) * n);
    for (uint32_t f = 0; f < doc.frame_count; ++f) {
        const float* frame = doc.values.data() + static_cast<size_t>(f) * doc.values_per_frame;
        for (uint32_t j = 0; j < n; ++j) clip.keys[static_cast<size_t>(f) * n + j] = keyFromChannels(doc.joints[j], frame);
    }
    out.clips.push_back(std::move(clip));
    out.source_path = path;
    out.unit_metres = unit_metres;
}

}  // namespace

namespace bvh {

Result importText(const char* data, size_t size, const char* path, const ImportOptions& options, const Logger& log,
                  Asset& out) {
    clearAsset(out);
    Result r = checkImportOptions(options, path, log);
    if (ok(r)) r = checkLimit(log, path, "bytes", static_cast<double>(size),
                              static_cast<double>(options.limits.max_file_bytes), "max_file_bytes");
    if (!ok(r)) return r;
    TextCursor text(data, size);
    Document doc;
    r = parseHierarchy(text, doc, path, log, options.limits);
    if (ok(r)) r = parseMotion(text, doc, path, log, options.limits);
    if (!ok(r)) return r;

    fillAsset(doc, path, options.bvh_unit_metres, out);
    r = validateAsset(out, path, log, options.limits);
    if (!ok(r)) {
        clearAsset(out);
        return r;
    }
    logf(log, LogLevel::Info, "%s: %u joints, %u end sites, %u frames at %g Hz", path, out.skeleton.jointCount(),
         doc.end_sites, doc.frame_count, 1.0 / doc.frame_time);
    return Result::Ok;
}

}  // namespace bvh

Result importBvh(const char* path, const ImportOptions& options, const Logger& log, Asset& out) {
    clearAsset(out);
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): a file path is required");
    std::vector<unsigned char> bytes;
    const Result r = readFileBytes(path, options.limits.max_file_bytes, log, bytes);
    if (!ok(r)) return r;
    return bvh::importText(reinterpret_cast<const char*>(bytes.data()), bytes.size(), path, options, log, out);
}

}  // namespace mlod
