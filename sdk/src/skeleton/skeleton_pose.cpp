#include "mlod/skeleton/skeleton_pose.hpp"

#include <cmath>

#include "mlod/core/pose.hpp"
#include "skeleton/reduced_palette.hpp"
#include "simd/pose_lanes.hpp"

namespace mlod {
namespace {

// Core sampleClip's interpolation for one joint (kept in step with sdk/src/core/pose.cpp;
// a test compares the two bit for bit).
inline void interpolate(const Transform& a, const Transform& b, float f, Transform& o) noexcept {
    o.translation = glm::mix(a.translation, b.translation, f);
    o.scale = glm::mix(a.scale, b.scale, f);
    Quat qb = b.rotation;
    if (glm::dot(a.rotation, qb) < 0.0f) qb = -qb;
    o.rotation = glm::normalize(glm::slerp(a.rotation, qb, f));
}

}  // namespace

void sampleKeptJoints(const Clip& clip, const ReducedSkeleton& reduced, float time, bool loop,
                      Transform* out) noexcept {
    if (clip.key_count == 0) return;
    const uint32_t nj = reduced.joint_count;
    const uint16_t* kept = reduced.kept.data();
    const uint32_t kc = reduced.kept_count;
    const ClipSamplePoint at = clipSamplePoint(clip, time, loop);  // core's rule, so results stay bit-equal
    const Transform* row_a = clip.keys.data() + static_cast<size_t>(at.k0) * nj;
    if (at.f == 0.0f) {
        for (uint32_t k = 0; k < kc; ++k) out[kept[k]] = row_a[kept[k]];
        return;
    }
    const Transform* row_b = row_a + nj;
    for (uint32_t k = 0; k < kc; ++k) {
        const uint32_t j = kept[k];
        interpolate(row_a[j], row_b[j], at.f, out[j]);
    }
}

namespace {

namespace lanes = simd::pose_lanes;

const float* floats(const Transform& t) noexcept { return reinterpret_cast<const float*>(&t); }

// A group of four kept joints with a fold in some lane: the local lanes built once, each
// folded lane's parent M_parent F made just before it (kept out of line so the common,
// fold-free group keeps one inlined call).
[[gnu::noinline]] void foldedGroup(const ReducedSkeleton& reduced, uint32_t s0, uint32_t count,
                                   const float* const trs[4], const float* const parent[4],
                                   float* const out[4]) noexcept {
    const float* fold[4] = {nullptr, nullptr, nullptr, nullptr};
    for (uint32_t i = 0; i < count; ++i) {
        const int32_t f = reduced.kept_fold[reduced.slot_compact[s0 + i]];
        if (f >= 0) fold[i] = &reduced.fold(static_cast<uint32_t>(f))[0][0];
    }
    float folded[4][16];
    lanes::localToModel4Folded(trs, parent, fold, out, count, folded);
}

}  // namespace

void reducedLocalToModel(const SkeletalGraph& /*graph*/, const ReducedSkeleton& reduced, const Transform* locals,
                         Mat4* out_model) noexcept {
    // Four kept joints at a time through core's lanes (simd/pose_lanes.hpp), in the level's
    // slot order (by depth: reduced_skeleton.hpp), each written at its compact index. A kept
    // joint under removed ones takes its kept parent's model matrix times the fold F of the
    // removed chain: model = (M_parent F) * local, the fold product first (affine). A plain
    // group (kept_group: four lanes, no root, no fold) tests nothing per lane.
    const uint32_t kc = reduced.kept_count;
    const uint16_t* const slot_compact = reduced.slot_compact.data();
    const uint16_t* const slot_joint = reduced.slot_joint.data();
    const int32_t* const slot_parent = reduced.slot_parent.data();
    for (uint32_t s0 = 0; s0 < kc; s0 += 4) {
        if (reduced.kept_group[s0 / 4] == ReducedSkeleton::kGroupPlain) {
            const uint16_t* const c = slot_compact + s0;
            const uint16_t* const j = slot_joint + s0;
            const int32_t* const p = slot_parent + s0;
            const float* const trs[4] = {floats(locals[j[0]]), floats(locals[j[1]]), floats(locals[j[2]]),
                                         floats(locals[j[3]])};
            const float* const parent[4] = {&out_model[p[0]][0][0], &out_model[p[1]][0][0], &out_model[p[2]][0][0],
                                            &out_model[p[3]][0][0]};
            float* const out[4] = {&out_model[c[0]][0][0], &out_model[c[1]][0][0], &out_model[c[2]][0][0],
                                   &out_model[c[3]][0][0]};
            lanes::localToModel4Parented(trs, parent, out);
            continue;
        }
        const uint32_t count = kc - s0 < 4 ? kc - s0 : 4;
        const float* trs[4];
        const float* parent[4];
        float* out[4];
        int32_t any_fold = -1;
        for (uint32_t i = 0; i < 4; ++i) {
            const uint32_t s = s0 + (i < count ? i : 0);
            trs[i] = floats(locals[slot_joint[s]]);
            const int32_t p = slot_parent[s];
            parent[i] = p == kNoParent ? nullptr : &out_model[p][0][0];
            out[i] = &out_model[slot_compact[s]][0][0];
            any_fold &= reduced.kept_fold[slot_compact[s]];  // stays negative only when every lane is -1
        }
        if (any_fold != -1) foldedGroup(reduced, s0, count, trs, parent, out);
        else lanes::localToModel4(trs, parent, out, count);
    }
}

// Kept entries model[k] * invBind (mul4, as in the full pose: same bits), then each removed
// joint's: its held entry M_A * (F_R invBind(R)) (the affine product when F_R invBind(R)'s
// last row is exact, 12 multiplies instead of 16; equal to mul4 but for the sign of zeros),
// or, merged into A and full_size, A's entry bitwise. The same bits on each ISA.
void reducedPaletteWith(const simd::PoseProducts& products, const Skeleton& skeleton, const ReducedSkeleton& reduced,
                        const Mat4* model, Mat4* out_palette, bool full_size) noexcept {
    if (reduced.kept_count == 0) return;
    products.palette(&model[0][0][0], &skeleton.inverse_bind[0][0][0], reduced.kept.data(), reduced.kept_count,
                     &out_palette[0][0][0]);
    simd::HeldEntries h;
    h.model = &model[0][0][0];
    h.removed_bind = &reduced.removed_bind[0][0][0];
    h.removed = reduced.removed.data();
    h.compact = reduced.compact.data();
    h.merge = reduced.merge.data();
    h.count = reduced.joint_count - reduced.kept_count;
    h.copy_merged = full_size;
    h.palette = &out_palette[0][0][0];
    products.held(h);
}

void reducedSkinningPalette(const Skeleton& skeleton, const ReducedSkeleton& reduced, const Mat4* model,
                            Mat4* out_palette) noexcept {
    reducedPaletteWith(simd::bestPoseProducts(), skeleton, reduced, model, out_palette, true);
}

void reducedMergedPalette(const Skeleton& skeleton, const ReducedSkeleton& reduced, const Mat4* model,
                          Mat4* out_palette) noexcept {
    reducedPaletteWith(simd::bestPoseProducts(), skeleton, reduced, model, out_palette, false);  // merged entries: never read
}

uint32_t remapInfluences(const ReducedSkeleton& reduced, const uint16_t* joints, const float* weights,
                         uint16_t* out_joints, float* out_weights) noexcept {
    uint16_t j[kMaxInfluences];
    float w[kMaxInfluences];
    uint32_t count = 0;
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        if (weights[s] == 0.0f) continue;
        const uint16_t target = reduced.merge[joints[s]];
        uint32_t i = 0;
        while (i < count && j[i] != target) ++i;
        if (i == count) {
            j[count] = target;
            w[count++] = weights[s];
        } else {
            w[i] += weights[s];
        }
    }
    // Insertion sort: at most kMaxInfluences entries, deterministic order.
    for (uint32_t a = 1; a < count; ++a) {
        const uint16_t jj = j[a];
        const float ww = w[a];
        uint32_t b = a;
        while (b > 0 && (w[b - 1] < ww || (w[b - 1] == ww && j[b - 1] > jj))) {
            j[b] = j[b - 1];
            w[b] = w[b - 1];
            --b;
        }
        j[b] = jj;
        w[b] = ww;
    }
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        out_joints[s] = s < count ? j[s] : 0;
        out_weights[s] = s < count ? w[s] : 0.0f;
    }
    return count;
}

uint32_t remapMeshInfluences(const SkinnedMesh& mesh, const ReducedSkeleton& reduced, uint16_t* out_joints,
                             float* out_weights) noexcept {
    uint32_t most = 0;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        const size_t base = static_cast<size_t>(v) * kMaxInfluences;
        const uint32_t c = remapInfluences(reduced, mesh.joints.data() + base, mesh.weights.data() + base,
                                           out_joints + base, out_weights + base);
        if (c > most) most = c;
    }
    return most;
}

}  // namespace mlod
