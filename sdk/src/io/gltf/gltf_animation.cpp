// Animation stage: one Clip per glTF animation, its joint channels sampled (LINEAR,
// STEP, CUBICSPLINE) onto a uniform key grid. Uniform sources keep their own keys.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

enum class Path { Translation, Rotation, Scale };
enum class Interpolation { Linear, Step, CubicSpline };

struct Channel {
    int joint;
    Path path;
    Interpolation interpolation;
    std::vector<float> times;
    std::vector<float> values;  // 3 or 4 per element; cubic: in-tangent, value, out-tangent per key
    int width;                  // 3 or 4
};

constexpr size_t kMaxClipTransforms = size_t(1) << 26;  // keys x joints, ~2.7 GB of Transform

Vec4 element(const Channel& ch, size_t index) {
    const float* p = &ch.values[index * static_cast<size_t>(ch.width)];
    return ch.width == 4 ? Vec4(p[0], p[1], p[2], p[3]) : Vec4(p[0], p[1], p[2], 0.0f);
}

// Value of key k (the middle element of a cubic triple).
Vec4 keyValue(const Channel& ch, size_t k) {
    return element(ch, ch.interpolation == Interpolation::CubicSpline ? 3 * k + 1 : k);
}

Vec4 slerp4(Vec4 a, Vec4 b, float u) {
    float d = glm::dot(a, b);
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995f) return glm::normalize(a + (b - a) * u);
    const float theta = std::acos(std::min(d, 1.0f));
    const float s = std::sin(theta);
    return (a * std::sin((1.0f - u) * theta) + b * std::sin(u * theta)) / s;
}

Vec4 sampleChannel(const Channel& ch, float t) {
    const size_t n = ch.times.size();
    if (t <= ch.times.front()) return keyValue(ch, 0);
    if (t >= ch.times.back()) return keyValue(ch, n - 1);
    const size_t k = static_cast<size_t>(std::upper_bound(ch.times.begin(), ch.times.end(), t) - ch.times.begin()) - 1;
    const float dt = ch.times[k + 1] - ch.times[k];
    if (!(dt > 0.0f)) return keyValue(ch, k + 1);
    const float u = (t - ch.times[k]) / dt;
    const bool rotation = ch.path == Path::Rotation;
    switch (ch.interpolation) {
        case Interpolation::Step: return keyValue(ch, k);
        case Interpolation::Linear: {
            const Vec4 a = keyValue(ch, k), b = keyValue(ch, k + 1);
            return rotation ? slerp4(a, b, u) : a + (b - a) * u;
        }
        case Interpolation::CubicSpline: {
            const Vec4 v0 = element(ch, 3 * k + 1), b0 = element(ch, 3 * k + 2);
            const Vec4 a1 = element(ch, 3 * (k + 1)), v1 = element(ch, 3 * (k + 1) + 1);
            const float u2 = u * u, u3 = u2 * u;
            const Vec4 p = (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * dt * b0 + (-2 * u3 + 3 * u2) * v1 +
                           (u3 - u2) * dt * a1;
            return rotation ? glm::normalize(p) : p;
        }
    }
    return keyValue(ch, k);
}

const char* pathName(Path p) {
    return p == Path::Translation ? "translation" : p == Path::Rotation ? "rotation" : "scale";
}

Result readChannel(const Context& c, size_t anim_index, size_t channel_index, const NodeGraph& g, Channel& out,
                   bool& used) {
    const tinygltf::Animation& anim = c.model.animations[anim_index];
    const tinygltf::AnimationChannel& ch = anim.channels[channel_index];
    used = false;
    if (ch.target_path == "weights") return Result::Ok;  // morph weights: morph targets are dropped
    const int node = ch.target_node;
    char what[160];
    std::snprintf(what, sizeof what, "animation %zu ('%s') channel %zu", anim_index, anim.name.c_str(), channel_index);
    if (node < 0 || static_cast<size_t>(node) >= c.model.nodes.size()) {
        logf(c.log, LogLevel::Info, "%s: %s targets no node; ignored", c.path, what);
        return Result::Ok;
    }
    const int joint = g.joint_of_node[static_cast<size_t>(node)];
    if (joint < 0 || (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale")) {
        logf(c.log, LogLevel::Info, "%s: %s targets %s of node %d, not a joint transform; ignored", c.path, what,
             ch.target_path.c_str(), node);
        return Result::Ok;
    }
    if (ch.sampler < 0 || static_cast<size_t>(ch.sampler) >= anim.samplers.size())
        return fail(c.log, Result::InvalidData, "%s: %s uses sampler %d, which does not exist", c.path, what,
                    ch.sampler);
    const tinygltf::AnimationSampler& s = anim.samplers[static_cast<size_t>(ch.sampler)];
    out.joint = joint;
    out.path = ch.target_path == "translation" ? Path::Translation
               : ch.target_path == "rotation"  ? Path::Rotation
                                               : Path::Scale;
    out.width = out.path == Path::Rotation ? 4 : 3;
    if (s.interpolation.empty() || s.interpolation == "LINEAR") out.interpolation = Interpolation::Linear;
    else if (s.interpolation == "STEP") out.interpolation = Interpolation::Step;
    else if (s.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::CubicSpline;
    else
        return fail(c.log, Result::Unsupported, "%s: %s has unknown interpolation '%s'", c.path, what,
                    s.interpolation.c_str());

    std::string label = std::string(what) + " input";
    Result r = readFloats(c, s.input, FloatFormat{1, kFloat}, label.c_str(), out.times);
    if (!ok(r)) return r;
    label = std::string(what) + " output";
    const bool rotation = out.path == Path::Rotation;
    // Core glTF: rotations may be normalized integers, translations and scales are floats.
    const unsigned encodings = rotation ? kFloat | kAnyNormalized : kFloat;
    r = readFloats(c, s.output, FloatFormat{out.width, encodings}, label.c_str(), out.values);
    if (!ok(r)) return r;
    const size_t n = out.times.size();
    if (n == 0) return fail(c.log, Result::InvalidData, "%s: %s has no keys", c.path, what);
    for (size_t k = 0; k < n; ++k) {
        if (!isFinite(out.times[k]) || out.times[k] < 0.0f)
            return fail(c.log, Result::InvalidData, "%s: %s key time %zu is not finite and non-negative (%g)", c.path,
                        what, k, out.times[k]);
        if (k > 0 && out.times[k] < out.times[k - 1])
            return fail(c.log, Result::InvalidData, "%s: %s key times decrease at key %zu", c.path, what, k);
    }
    const size_t per_key = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
    if (out.values.size() != n * per_key * static_cast<size_t>(out.width))
        return fail(c.log, Result::InvalidData, "%s: %s has %zu output values for %zu keys", c.path, what,
                    out.values.size() / static_cast<size_t>(out.width), n);
    for (size_t i = 0; i < out.values.size(); ++i)
        if (!isFinite(out.values[i]))
            return fail(c.log, Result::InvalidData, "%s: %s (%s) output value %zu is not finite", c.path, what,
                        pathName(out.path), i / static_cast<size_t>(out.width));
    if (rotation)
        for (size_t k = 0; k < n; ++k)
            if (!(glm::length(keyValue(out, k)) > 0.0f))
                return fail(c.log, Result::InvalidData, "%s: %s rotation key %zu is a zero quaternion", c.path, what, k);
    used = true;
    return Result::Ok;
}

// Uniform when every time sits on t0 + k*dt within 0.1% of dt.
bool isUniform(const std::vector<float>& t, float& dt) {
    if (t.size() < 2) return false;
    dt = (t.back() - t.front()) / static_cast<float>(t.size() - 1);
    if (!(dt > 0.0f)) return false;
    for (size_t k = 0; k < t.size(); ++k)
        if (std::fabs(t[k] - (t.front() + static_cast<float>(k) * dt)) > 1e-3f * dt) return false;
    return true;
}

struct KeyGrid {
    uint32_t count = 1;
    float first = 0.0f;
    float rate = 30.0f;
    bool source_keys = false;  // key k is source key k of every channel
};

Result chooseGrid(const Context& c, const std::vector<Channel>& channels, const ImportOptions& options,
                  const char* clip_label, KeyGrid& grid) {
    float t_min = channels.front().times.front(), t_max = channels.front().times.back();
    for (const Channel& ch : channels) {
        t_min = std::min(t_min, ch.times.front());
        t_max = std::max(t_max, ch.times.back());
    }
    // Before any key is made: an absurd key time (1e30 s) would otherwise read as a clip that long.
    char what[200];
    std::snprintf(what, sizeof what, "seconds for the last key of %s", clip_label);
    Result limited = checkLimit(c.log, c.path, what, t_max, c.limits.max_clip_seconds, "max_clip_seconds");
    if (!ok(limited)) return limited;
    // Shared uniform times: keep them exactly.
    const Channel& first = channels.front();
    float dt0 = 0.0f;
    bool shared = isUniform(first.times, dt0) || first.times.size() == 1;
    for (const Channel& ch : channels) {
        if (!shared) break;
        float dt = 0.0f;
        shared = ch.times.size() == first.times.size() &&
                 std::fabs(ch.times.front() - first.times.front()) <= 1e-3f * std::max(dt0, 1e-3f) &&
                 (ch.times.size() == 1 || (isUniform(ch.times, dt) && std::fabs(dt - dt0) <= 1e-3f * dt0));
    }
    if (shared) {
        grid.count = static_cast<uint32_t>(first.times.size());
        grid.first = first.times.front();
        grid.rate = grid.count > 1 ? 1.0f / dt0 : 30.0f;
        std::snprintf(what, sizeof what, "keys per second in %s", clip_label);
        limited = checkLimit(c.log, c.path, what, grid.rate, c.limits.max_sample_rate, "max_sample_rate");
        if (!ok(limited)) return limited;
        grid.source_keys = true;
        return Result::Ok;
    }
    // Densest sampler: most keys per second over its own span.
    float rate = 0.0f;
    for (const Channel& ch : channels) {
        const float span = ch.times.back() - ch.times.front();
        if (ch.times.size() > 1 && span > 0.0f) rate = std::max(rate, static_cast<float>(ch.times.size() - 1) / span);
    }
    rate = std::min(rate, c.limits.max_sample_rate);  // two source keys 1 ns apart do not set the rate
    if (options.resample_rate > 0.0f) rate = options.resample_rate;
    if (!(rate > 0.0f)) rate = 30.0f;
    const double span = static_cast<double>(t_max) - t_min;
    const double intervals = std::ceil(span * rate - 1e-3);
    if (intervals + 1.0 > static_cast<double>(kMaxClipTransforms))
        return fail(c.log, Result::Unsupported, "%s: %s would need %.0f keys", c.path, clip_label, intervals + 1.0);
    std::snprintf(what, sizeof what, "keys for %s", clip_label);
    limited = checkLimit(c.log, c.path, what, std::max(intervals, 0.0) + 1.0, c.limits.max_clip_keys, "max_clip_keys");
    if (!ok(limited)) return limited;
    grid.count = static_cast<uint32_t>(std::max(intervals, 0.0)) + 1;
    grid.first = t_min;
    // Stretch the rate slightly so the last key lands on the last source time.
    grid.rate = grid.count > 1 ? static_cast<float>((grid.count - 1) / span) : rate;
    grid.source_keys = false;
    return Result::Ok;
}

Transform composeKey(const NodeGraph& g, int joint, const Transform& node_local) {
    if (!g.joint_has_prefix[static_cast<size_t>(joint)]) return node_local;
    return fromMatrix(g.joint_prefix[static_cast<size_t>(joint)] * toMatrix(node_local));
}

}  // namespace

Result buildClips(const Context& c, const NodeGraph& g, const Skeleton& skeleton, const ImportOptions& options,
                  Asset& asset) {
    const uint32_t joint_count = skeleton.jointCount();
    for (size_t a = 0; a < c.model.animations.size(); ++a) {
        const tinygltf::Animation& anim = c.model.animations[a];
        char clip_label[160];
        std::snprintf(clip_label, sizeof clip_label, "animation %zu ('%s')", a, anim.name.c_str());
        std::vector<Channel> channels;
        for (size_t ci = 0; ci < anim.channels.size(); ++ci) {
            Channel ch;
            bool used = false;
            Result r = readChannel(c, a, ci, g, ch, used);
            if (!ok(r)) return r;
            if (used) channels.push_back(std::move(ch));
        }
        Clip clip(asset.resource);
        clip.name = anim.name.c_str();
        KeyGrid grid;
        if (channels.empty()) {
            logf(c.log, LogLevel::Warning, "%s: %s animates no joint; it holds the bind pose", c.path, clip_label);
        } else {
            Result r = chooseGrid(c, channels, options, clip_label, grid);
            if (!ok(r)) return r;
        }
        if (static_cast<size_t>(grid.count) * joint_count > kMaxClipTransforms)
            return fail(c.log, Result::Unsupported, "%s: %s would need %u keys for %u joints", c.path, clip_label,
                        grid.count, joint_count);
        clip.key_count = grid.count;
        clip.first_key_time = grid.first;
        clip.sample_rate = grid.rate;
        clip.duration = grid.first;
        for (const Channel& ch : channels) clip.duration = std::max(clip.duration, ch.times.back());

        // Rest locals of each joint's own node (before folding), then channels override parts.
        std::vector<Transform> node_locals(joint_count);
        std::vector<bool> animated(joint_count, false);
        for (uint32_t j = 0; j < joint_count; ++j)
            node_locals[j] = g.local_trs[static_cast<size_t>(g.node_of_joint[j])];
        for (const Channel& ch : channels) animated[static_cast<size_t>(ch.joint)] = true;

        clip.keys.resize(static_cast<size_t>(grid.count) * joint_count);
        std::vector<Transform> pose(joint_count);
        for (uint32_t k = 0; k < grid.count; ++k) {
            const float t = grid.first + static_cast<float>(k) / grid.rate;
            pose = node_locals;
            for (const Channel& ch : channels) {
                const Vec4 v = grid.source_keys ? keyValue(ch, k) : sampleChannel(ch, t);
                Transform& local = pose[static_cast<size_t>(ch.joint)];
                if (ch.path == Path::Translation) local.translation = Vec3(v);
                else if (ch.path == Path::Scale) local.scale = Vec3(v);
                else local.rotation = glm::normalize(Quat(v.w, v.x, v.y, v.z));
            }
            for (uint32_t j = 0; j < joint_count; ++j)
                clip.keys[static_cast<size_t>(k) * joint_count + j] =
                    animated[j] ? composeKey(g, static_cast<int>(j), pose[j]) : skeleton.bind_local[j];
        }
        asset.clips.push_back(std::move(clip));
    }
    return Result::Ok;
}

}  // namespace mlod::gltf
