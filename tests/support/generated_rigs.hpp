// Generated test characters with known structure (a humanoid and a bent tube), so tests
// and benchmarks of every layer can assert exact properties without a file on disk.
// Both pass validateAsset, have exact inverse binds (skinning at bind reproduces the
// mesh) and are deterministic (same arguments, bit-identical asset).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod::test {

struct BipedOptions {
    uint32_t segments_per_bone = 8;  // vertices around each tube (at least 3)
    uint32_t rings_per_bone = 4;     // rings along each tube (at least 2)
    uint32_t clip_keys = 60;         // keys of the clip "wave" (at least 1)
    float clip_rate = 30.0f;         // keys per second (30 when not positive)
};

// Humanoid: root "hips"; "spine_01","spine_02","spine_03","chest" (hub: parent + neck + 2 shoulders), "neck","head";
// per side s in {"l","r"}: "shoulder_s","upper_arm_s","forearm_s","hand_s" (hub: parent + 5 fingers),
// fingers "thumb_01_s".."thumb_03_s","index_01_s".."_03_s","middle_..","ring_..","pinky_.." (3 joints each, _03 is the leaf),
// legs "thigh_s","shin_s","foot_s","toe_s" (toe is the leaf). Bind pose: a T-pose in metres (about 1.8 m tall),
// Y up, facing +Z, the left side on +X; every bind rotation is the identity.
// Mesh: a capped tube from each joint to each of its children (owned by the joint) and one past every leaf,
// weights blended with the owner's parent near the start and with the child near the end (2 influences at most).
// One clip "wave" with clip_keys keys: arms and fingers swing and come back, spine sways, legs step, hips bob;
// "chest", "neck", "head", the shoulders, hands, feet and toes stay exactly still (their keys equal bind_local).
void makeBiped(Asset& out, const BipedOptions& options = {});

// A tube along +Y (radius 0.1, length 1 per joint) bent by a chain of `joint_count` joints ("bone_0".. root first),
// with about `target_triangles` triangles (choose rings x segments to get within 2% of it, at least 8 segments
// around), weights blended between neighbouring joints, normals, uv0, and a clip "bend" of `clip_keys` keys that bends
// every joint about Z and back. Sizes from a few hundred to 100k triangles must work. joint_count 0 is taken as 1,
// clip_keys 0 as 1; the smallest tube has 32 triangles. The clip plays at 30 keys per second.
void makeTube(Asset& out, uint32_t joint_count, uint32_t target_triangles, uint32_t clip_keys = 48);

// `clip`'s keys, `keys` of them at its sample rate (30 when not positive): the bind pose, but for
// `joint` turned about Z by angle(k) radians at key k (the one-joint clips of the layer tests).
template <class AngleOfKey>
void setZTurnKeys(const Skeleton& skeleton, Clip& clip, uint32_t keys, uint32_t joint, AngleOfKey angle) {
    const uint32_t n = skeleton.jointCount();
    if (!(clip.sample_rate > 0.0f)) clip.sample_rate = 30.0f;
    clip.key_count = keys;
    clip.duration = static_cast<float>(keys - 1) / clip.sample_rate;
    clip.keys.resize(static_cast<size_t>(keys) * n);
    for (uint32_t k = 0; k < keys; ++k)
        for (uint32_t j = 0; j < n; ++j) {
            Transform key = skeleton.bind_local[j];
            if (j == joint) key.rotation = glm::angleAxis(angle(k), Vec3(0.0f, 0.0f, 1.0f));
            clip.keys[static_cast<size_t>(k) * n + j] = key;
        }
}

}  // namespace mlod::test
