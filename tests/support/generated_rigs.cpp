#include "support/generated_rigs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace mlod::test {
namespace {

// Up to two influences for one ring of a tube (weights sum to 1, larger first after normalization).
struct RingWeights {
    uint16_t joint_a = 0;
    float weight_a = 1.0f;
    uint16_t joint_b = 0;
    float weight_b = 0.0f;
};

void setInfluences(SkinnedMesh& mesh, uint32_t v, const RingWeights& w) {
    const size_t base = static_cast<size_t>(v) * kMaxInfluences;
    mesh.joints[base] = w.joint_a;
    mesh.weights[base] = w.weight_a;
    mesh.joints[base + 1] = w.joint_b;
    mesh.weights[base + 1] = w.weight_b;
}

// Appends a capped tube from `a` to `b`: `rings` rings of `segments` + 1 vertices (the seam column is
// duplicated so uv0 wraps cleanly) plus one pole per cap; 2 * segments * rings triangles, wound outwards.
// `weights_at(t)` gives the influences of the ring at fraction t in [0, 1] along the tube.
template <class WeightsAt>
void appendTube(SkinnedMesh& mesh, const Vec3& a, const Vec3& b, float radius, uint32_t segments, uint32_t rings,
                float v_start, float v_end, WeightsAt weights_at) {
    const Vec3 axis = b - a;
    const float length = glm::length(axis);
    const Vec3 d = axis / length;
    const Vec3 ref = std::fabs(d.z) < 0.9f ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
    const Vec3 u = glm::normalize(glm::cross(d, ref));
    const Vec3 w = glm::cross(d, u);  // (u, w, d) is right-handed
    const float cap_height = std::min(radius * 0.5f, length * 0.25f);

    const uint32_t columns = segments + 1;
    const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
    const uint32_t count = rings * columns + 2;
    const size_t old_slots = static_cast<size_t>(first) * kMaxInfluences;
    mesh.positions.resize(first + count);
    mesh.normals.resize(first + count);
    mesh.uv0.resize(first + count);
    mesh.joints.resize(old_slots + static_cast<size_t>(count) * kMaxInfluences, 0);
    mesh.weights.resize(old_slots + static_cast<size_t>(count) * kMaxInfluences, 0.0f);

    for (uint32_t r = 0; r < rings; ++r) {
        const float t = static_cast<float>(r) / static_cast<float>(rings - 1);
        const RingWeights rw = weights_at(t);
        const Vec3 centre = a + axis * t;
        for (uint32_t s = 0; s < columns; ++s) {
            const float angle = 2.0f * kPi * static_cast<float>(s % segments) / static_cast<float>(segments);
            const Vec3 n = u * std::cos(angle) + w * std::sin(angle);
            const uint32_t v = first + r * columns + s;
            mesh.positions[v] = centre + n * radius;
            mesh.normals[v] = n;
            mesh.uv0[v] = Vec2(static_cast<float>(s) / static_cast<float>(segments), v_start + (v_end - v_start) * t);
            setInfluences(mesh, v, rw);
        }
    }
    const uint32_t pole_start = first + rings * columns, pole_end = pole_start + 1;
    mesh.positions[pole_start] = a - d * cap_height;
    mesh.normals[pole_start] = -d;
    mesh.uv0[pole_start] = Vec2(0.5f, v_start);
    setInfluences(mesh, pole_start, weights_at(0.0f));
    mesh.positions[pole_end] = b + d * cap_height;
    mesh.normals[pole_end] = d;
    mesh.uv0[pole_end] = Vec2(0.5f, v_end);
    setInfluences(mesh, pole_end, weights_at(1.0f));

    for (uint32_t r = 0; r + 1 < rings; ++r) {
        for (uint32_t s = 0; s < segments; ++s) {
            const uint32_t i0 = first + r * columns + s, i1 = i0 + 1;
            const uint32_t i3 = i0 + columns, i2 = i3 + 1;
            mesh.indices.insert(mesh.indices.end(), {i0, i1, i2, i0, i2, i3});
        }
    }
    const uint32_t last_ring = first + (rings - 1) * columns;
    for (uint32_t s = 0; s < segments; ++s) {
        mesh.indices.insert(mesh.indices.end(), {pole_start, first + s + 1, first + s});
        mesh.indices.insert(mesh.indices.end(), {pole_end, last_ring + s, last_ring + s + 1});
    }
}

// Sorts the two slots (largest first, ties by joint) and drops a zero second slot, as the model requires.
RingWeights blend(uint16_t owner, uint16_t other, float other_weight) {
    RingWeights w;
    if (other_weight <= 0.0f || other == owner) {
        w.joint_a = owner;
        return w;
    }
    const float owner_weight = 1.0f - other_weight;
    const bool owner_first = owner_weight > other_weight || (owner_weight == other_weight && owner < other);
    w.joint_a = owner_first ? owner : other;
    w.weight_a = owner_first ? owner_weight : other_weight;
    w.joint_b = owner_first ? other : owner;
    w.weight_b = owner_first ? other_weight : owner_weight;
    return w;
}

void finishSkeleton(Skeleton& skeleton) {
    Array<Mat4> model(skeleton.jointCount(), Mat4(1.0f), skeleton.inverse_bind.get_allocator());
    bindModelMatrices(skeleton, model.data());
    for (uint32_t j = 0; j < skeleton.jointCount(); ++j) skeleton.inverse_bind[j] = glm::inverse(model[j]);
}

void finishMesh(SkinnedMesh& mesh) {
    uint32_t widest = 0;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        uint32_t n = 0;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) n += mesh.weights[static_cast<size_t>(v) * kMaxInfluences + s] > 0.0f;
        widest = std::max(widest, n);
    }
    mesh.max_influences = widest;
    MaterialRange range;
    range.triangle_count = mesh.triangleCount();
    mesh.materials.push_back(range);
}

// ---- Biped ----

struct BipedJoint {
    std::string name;
    int32_t parent;
    Vec3 offset;     // bind translation relative to the parent
    float radius;    // of the tubes from this joint to its children (and past it when a leaf)
    float tip;       // length of the tube past a leaf (0 for inner joints)
};

// Adds `name` and returns its index.
int32_t push(std::vector<BipedJoint>& joints, std::string name, int32_t parent, Vec3 offset, float radius,
             float tip = 0.0f) {
    joints.push_back({std::move(name), parent, offset, radius, tip});
    return static_cast<int32_t>(joints.size() - 1);
}

std::vector<BipedJoint> bipedJoints() {
    std::vector<BipedJoint> j;
    const int32_t hips = push(j, "hips", kNoParent, Vec3(0.0f, 0.95f, 0.0f), 0.12f);
    const int32_t spine_01 = push(j, "spine_01", hips, Vec3(0.0f, 0.10f, 0.0f), 0.12f);
    const int32_t spine_02 = push(j, "spine_02", spine_01, Vec3(0.0f, 0.12f, 0.0f), 0.12f);
    const int32_t spine_03 = push(j, "spine_03", spine_02, Vec3(0.0f, 0.12f, 0.0f), 0.13f);
    const int32_t chest = push(j, "chest", spine_03, Vec3(0.0f, 0.12f, 0.0f), 0.06f);
    const int32_t neck = push(j, "neck", chest, Vec3(0.0f, 0.10f, 0.0f), 0.05f);
    push(j, "head", neck, Vec3(0.0f, 0.08f, 0.0f), 0.09f, 0.17f);  // top of the head at 1.80 m
    for (int side = 0; side < 2; ++side) {
        const std::string s = side == 0 ? "_l" : "_r";
        const float x = side == 0 ? 1.0f : -1.0f;  // the left side is +X
        const int32_t shoulder = push(j, "shoulder" + s, chest, Vec3(0.05f * x, 0.04f, 0.0f), 0.05f);
        const int32_t upper_arm = push(j, "upper_arm" + s, shoulder, Vec3(0.13f * x, 0.0f, 0.0f), 0.045f);
        const int32_t forearm = push(j, "forearm" + s, upper_arm, Vec3(0.28f * x, 0.0f, 0.0f), 0.04f);
        const int32_t hand = push(j, "hand" + s, forearm, Vec3(0.26f * x, 0.0f, 0.0f), 0.012f);
        struct Finger { const char* name; Vec3 base; Vec3 step; };
        const Finger fingers[5] = {
            {"thumb", Vec3(0.03f, -0.01f, 0.04f), Vec3(0.03f, 0.0f, 0.015f)},
            {"index", Vec3(0.09f, 0.0f, 0.03f), Vec3(0.035f, 0.0f, 0.0f)},
            {"middle", Vec3(0.095f, 0.0f, 0.01f), Vec3(0.038f, 0.0f, 0.0f)},
            {"ring", Vec3(0.09f, 0.0f, -0.01f), Vec3(0.034f, 0.0f, 0.0f)},
            {"pinky", Vec3(0.08f, 0.0f, -0.03f), Vec3(0.028f, 0.0f, 0.0f)},
        };
        for (const Finger& f : fingers) {
            const Vec3 mirror(x, 1.0f, 1.0f);
            int32_t parent = hand;
            for (int k = 1; k <= 3; ++k) {
                const std::string name = std::string(f.name) + "_0" + std::to_string(k) + s;
                const Vec3 offset = (k == 1 ? f.base : f.step) * mirror;
                parent = push(j, name, parent, offset, 0.009f, k == 3 ? 0.025f : 0.0f);
            }
        }
        const int32_t thigh = push(j, "thigh" + s, hips, Vec3(0.10f * x, -0.05f, 0.0f), 0.07f);
        const int32_t shin = push(j, "shin" + s, thigh, Vec3(0.0f, -0.42f, 0.0f), 0.05f);
        const int32_t foot = push(j, "foot" + s, shin, Vec3(0.0f, -0.42f, 0.0f), 0.04f);
        push(j, "toe" + s, foot, Vec3(0.0f, -0.04f, 0.12f), 0.03f, 0.06f);
    }
    return j;
}

// Local rotation of the clip "wave" for joint `name` at phase `phase` in [0, 2 pi], or false when the
// joint stays still. `swing` = (1 - cos phase) / 2 goes out and comes back; sin(phase) sways both ways.
bool waveRotation(const std::string& name, float phase, Quat& out) {
    const float swing = 0.5f * (1.0f - std::cos(phase));
    const float sway = std::sin(phase);
    const bool left = name.size() > 2 && name.compare(name.size() - 2, 2, "_l") == 0;
    const float side = left ? 1.0f : -1.0f;
    const auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
    const Vec3 z(0, 0, 1), x(1, 0, 0), y(0, 1, 0);
    if (starts("spine_")) out = glm::angleAxis(0.08f * sway, z);
    else if (starts("upper_arm")) out = glm::angleAxis(side * (left ? 1.1f : 0.5f) * swing, z);
    else if (starts("forearm")) out = glm::angleAxis(side * 0.6f * std::sin(2.0f * phase), z) * glm::angleAxis(0.2f * swing, y);
    else if (starts("thumb")) out = glm::angleAxis(-side * 0.5f * swing, y);
    else if (starts("index") || starts("middle") || starts("ring") || starts("pinky")) out = glm::angleAxis(-side * 0.7f * swing, z);
    else if (starts("thigh")) out = glm::angleAxis(side * 0.45f * sway, x);
    else if (starts("shin")) out = glm::angleAxis(0.6f * swing, x);
    else return false;
    return true;
}

}  // namespace

void makeBiped(Asset& out, const BipedOptions& options) {
    clearAsset(out);
    const uint32_t segments = std::max(3u, options.segments_per_bone);
    const uint32_t rings = std::max(2u, options.rings_per_bone);
    const uint32_t keys = std::max(1u, options.clip_keys);
    const float rate = options.clip_rate > 0.0f ? options.clip_rate : 30.0f;
    const std::vector<BipedJoint> joints = bipedJoints();

    Skeleton& skeleton = out.skeleton;
    for (const BipedJoint& j : joints) {
        Transform local;
        local.translation = j.offset;
        skeleton.addJoint(j.name.c_str(), j.parent, local, Mat4(1.0f));
    }
    finishSkeleton(skeleton);
    Array<Mat4> model(skeleton.jointCount(), Mat4(1.0f), out.resource);
    bindModelMatrices(skeleton, model.data());
    const auto position = [&](size_t joint) { return Vec3(model[joint][3]); };

    // Tubes: one from every joint to each child (owned by the joint), one past every leaf.
    SkinnedMesh& mesh = out.mesh;
    mesh.resizeVertices(0, true, true);
    constexpr float kBlendZone = 0.3f;  // fraction of a tube's length blended at each end
    for (size_t c = 0; c < joints.size(); ++c) {
        const int32_t p = joints[c].parent;
        if (p == kNoParent) continue;
        const uint16_t owner = static_cast<uint16_t>(p);
        const int32_t grand = joints[p].parent;
        const uint16_t before = grand == kNoParent ? owner : static_cast<uint16_t>(grand);
        const uint16_t after = static_cast<uint16_t>(c);
        appendTube(mesh, position(p), position(c), joints[p].radius, segments, rings, 0.0f, 1.0f, [&](float t) {
            if (t < kBlendZone) return blend(owner, before, 0.5f * (1.0f - t / kBlendZone));
            if (t > 1.0f - kBlendZone) return blend(owner, after, 0.5f * (1.0f - (1.0f - t) / kBlendZone));
            return blend(owner, owner, 0.0f);
        });
    }
    for (size_t c = 0; c < joints.size(); ++c) {
        if (joints[c].tip <= 0.0f) continue;
        const uint16_t owner = static_cast<uint16_t>(c);
        const uint16_t parent = static_cast<uint16_t>(joints[c].parent);
        const Vec3 dir = glm::normalize(joints[c].offset);
        appendTube(mesh, position(c), position(c) + dir * joints[c].tip, joints[c].radius, segments, rings, 0.0f, 1.0f,
                   [&](float t) { return blend(owner, parent, t < kBlendZone ? 0.5f * (1.0f - t / kBlendZone) : 0.0f); });
    }
    finishMesh(mesh);

    Clip clip(out.resource);
    clip.name = "wave";
    clip.sample_rate = rate;
    clip.key_count = keys;
    clip.duration = static_cast<float>(keys - 1) / rate;
    const uint32_t n = skeleton.jointCount();
    clip.keys.resize(static_cast<size_t>(keys) * n);
    for (uint32_t k = 0; k < keys; ++k) {
        const float phase = keys > 1 ? 2.0f * kPi * static_cast<float>(k) / static_cast<float>(keys - 1) : 0.0f;
        for (uint32_t j = 0; j < n; ++j) {
            Transform key = skeleton.bind_local[j];
            Quat rotation;
            if (waveRotation(joints[j].name, phase, rotation)) key.rotation = rotation;
            if (j == 0) key.translation.y += 0.03f * std::sin(2.0f * phase);  // the hips bob twice per cycle
            clip.keys[static_cast<size_t>(k) * n + j] = key;
        }
    }
    out.clips.push_back(std::move(clip));
    out.source_path = "generated:biped";
    out.source.vertices = mesh.vertexCount();
    out.source.triangles = mesh.triangleCount();
    out.source.mesh_primitives = 1;
}

// ---- Tube ----

namespace {

// rings x segments (2 * segments * rings triangles with caps) nearest to the target, segments >= 8;
// among equally near choices the one whose quads are closest to square.
void chooseTubeResolution(uint32_t target, float length, uint32_t& segments, uint32_t& rings) {
    const float circumference = 2.0f * kPi * 0.1f;
    segments = 8;
    rings = 2;
    uint64_t best_error = UINT64_MAX;
    float best_aspect = 0.0f;
    for (uint32_t s = 8; s <= 256; ++s) {
        const uint32_t r = std::max<uint32_t>(2, static_cast<uint32_t>(std::lround(target / (2.0 * s))));
        const uint64_t tris = 2ull * s * r;
        const uint64_t error = tris > target ? tris - target : target - tris;
        const float quad_w = circumference / static_cast<float>(s), quad_h = length / static_cast<float>(r - 1);
        const float aspect = std::fabs(std::log(quad_w / quad_h));
        if (error < best_error || (error == best_error && aspect < best_aspect)) {
            best_error = error;
            best_aspect = aspect;
            segments = s;
            rings = r;
        }
    }
}

}  // namespace

void makeTube(Asset& out, uint32_t joint_count, uint32_t target_triangles, uint32_t clip_keys) {
    clearAsset(out);
    const uint32_t n = std::max(1u, joint_count);
    const uint32_t keys = std::max(1u, clip_keys);
    const float length = static_cast<float>(n);
    constexpr float kRadius = 0.1f;

    Skeleton& skeleton = out.skeleton;
    for (uint32_t j = 0; j < n; ++j) {
        Transform local;
        local.translation = j == 0 ? Vec3(0.0f) : Vec3(0.0f, 1.0f, 0.0f);
        const std::string name = "bone_" + std::to_string(j);
        skeleton.addJoint(name.c_str(), j == 0 ? kNoParent : static_cast<int32_t>(j - 1), local, Mat4(1.0f));
    }
    finishSkeleton(skeleton);

    uint32_t segments = 8, rings = 2;
    chooseTubeResolution(target_triangles, length, segments, rings);
    SkinnedMesh& mesh = out.mesh;
    mesh.resizeVertices(0, true, true);
    // Joint i spans y in [i, i + 1]; a quarter unit either side of each inner joint is blended.
    appendTube(mesh, Vec3(0.0f), Vec3(0.0f, length, 0.0f), kRadius, segments, rings, 0.0f, 1.0f, [&](float t) {
        const float y = t * length;
        const uint32_t i = std::min(n - 1, static_cast<uint32_t>(y));
        const float f = y - static_cast<float>(i);
        if (f < 0.25f && i > 0) return blend(static_cast<uint16_t>(i), static_cast<uint16_t>(i - 1), 0.5f - 2.0f * f);
        if (f > 0.75f && i + 1 < n) return blend(static_cast<uint16_t>(i), static_cast<uint16_t>(i + 1), 2.0f * (f - 0.75f));
        return blend(static_cast<uint16_t>(i), static_cast<uint16_t>(i), 0.0f);
    });
    finishMesh(mesh);

    Clip clip(out.resource);
    clip.name = "bend";
    clip.sample_rate = 30.0f;
    clip.key_count = keys;
    clip.duration = static_cast<float>(keys - 1) / clip.sample_rate;
    clip.keys.resize(static_cast<size_t>(keys) * n);
    for (uint32_t k = 0; k < keys; ++k) {
        const float phase = keys > 1 ? kPi * static_cast<float>(k) / static_cast<float>(keys - 1) : 0.0f;
        const float angle = 0.6f * std::sin(phase) / std::sqrt(static_cast<float>(n));  // out and back
        for (uint32_t j = 0; j < n; ++j) {
            Transform key = skeleton.bind_local[j];
            key.rotation = glm::angleAxis(angle, Vec3(0.0f, 0.0f, 1.0f));
            clip.keys[static_cast<size_t>(k) * n + j] = key;
        }
    }
    out.clips.push_back(std::move(clip));
    out.source_path = "generated:tube";
    out.source.vertices = mesh.vertexCount();
    out.source.triangles = mesh.triangleCount();
    out.source.mesh_primitives = 1;
}

}  // namespace mlod::test
