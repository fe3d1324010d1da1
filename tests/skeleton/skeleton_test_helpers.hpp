// Helpers for the [skeleton] tests: hand-made skeletons and the structural checks
// (tree, homotopy, nesting) every reduced skeleton must pass.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

#include "mlod/core/model.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "mlod/skeleton/reduced_skeleton.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"

namespace mlod::test {

// The paper's skeleton layer: bind-pose freeze, energy order.
inline SkeletonLodOptions paperMode() {
    SkeletonLodOptions o;
    o.hold = SkeletonHold::BindPose;
    o.order = SkeletonOrder::Energy;
    return o;
}

// The bind-pose freeze of a graph's skeleton (from its inverse binds), for tests that build
// a graph and an order by hand.
struct BindHeld {
    std::vector<Transform> trs;
    std::vector<Mat4> matrix;
    std::vector<uint8_t> similar;
    explicit BindHeld(const SkeletalGraph& g) : trs(g.jointCount()), matrix(g.jointCount()), similar(g.jointCount()) {
        for (uint32_t j = 0; j < g.jointCount(); ++j) {
            const int32_t p = g.parents()[j];
            const glm::dmat4 model = glm::affineInverse(glm::dmat4(g.inverseBind(j)));
            matrix[j] = p == kNoParent ? Mat4(model) : Mat4(glm::dmat4(g.inverseBind(static_cast<uint32_t>(p))) * model);
            similar[j] = asSimilarity(matrix[j], trs[j]) ? 1 : 0;
        }
    }
    HeldPose pose() const { return HeldPose{trs.data(), matrix.data(), similar.data()}; }
};

// Appends a joint with bind rotation identity at `offset` from its parent; the inverse
// bind is the inverse of its model matrix, so the asset is consistent.
inline uint32_t addBoneJoint(Skeleton& s, const char* name, int32_t parent, const Vec3& offset) {
    Transform t;
    t.translation = offset;
    Mat4 model = toMatrix(t);
    if (parent != kNoParent) model = glm::inverse(s.inverse_bind[parent]) * model;
    return s.addJoint(name, parent, t, glm::inverse(model));
}

// Describes every way `reduced` fails to be a homotopic simplification of the graph's
// skeleton (empty when it is one): kept parents are kept ancestors, the tree is the
// same once contracted onto non-MINOR joints, leaves are exactly the end effectors,
// non-MINOR joints are all kept and the remap points at a kept ancestor.
inline std::string homotopyProblems(const SkeletalGraph& g, const ReducedSkeleton& r, const DropOrder* order = nullptr) {
    std::string problems;
    const uint32_t n = g.jointCount();
    const int32_t* parents = g.parents();
    auto isAncestor = [&](int32_t a, int32_t j) {
        for (int32_t p = parents[j]; p != kNoParent; p = parents[p])
            if (p == a) return true;
        return false;
    };
    auto nearestNonMinor = [&](int32_t j, bool in_reduced) {
        int32_t p = j;
        do {
            if (in_reduced) {
                const int32_t k = r.compact[p];
                p = r.parentOriginal(static_cast<uint32_t>(k));
            } else {
                p = parents[p];
            }
        } while (p != kNoParent && g.label(static_cast<uint32_t>(p)) == JointLabel::Minor);
        return p;
    };
    std::vector<uint32_t> reduced_children(n, 0);
    uint32_t kept_seen = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const bool kept = r.isKept(j);
        const bool may_go = order ? order->removable(j) : g.removable(j);
        if (!may_go && !kept) problems += "non-MINOR joint " + std::to_string(j) + " removed\n";
        if (!kept) {
            const uint32_t a = r.remap[j];
            if (!r.isKept(a) || !isAncestor(static_cast<int32_t>(a), static_cast<int32_t>(j)))
                problems += "remap of " + std::to_string(j) + " is not a kept ancestor\n";
            continue;
        }
        if (r.kept[r.compact[j]] != j) problems += "compact index of " + std::to_string(j) + " is wrong\n";
        ++kept_seen;
        const int32_t p = r.parentOriginal(r.compact[j]);
        if ((p == kNoParent) != (parents[j] == kNoParent)) problems += "root status of " + std::to_string(j) + "\n";
        if (p != kNoParent) {
            if (!r.isKept(static_cast<uint32_t>(p)) || !isAncestor(p, static_cast<int32_t>(j)))
                problems += "parent of " + std::to_string(j) + " is not a kept ancestor\n";
            ++reduced_children[p];
            if (g.label(j) != JointLabel::Minor && nearestNonMinor(static_cast<int32_t>(j), true) !=
                                                       nearestNonMinor(static_cast<int32_t>(j), false))
                problems += "hub structure differs above " + std::to_string(j) + "\n";
        }
    }
    if (kept_seen != r.kept_count) problems += "kept_count disagrees with the remap\n";
    // Joints above a removed non-MINOR joint (a subtree moving no vertex) may become leaves.
    std::vector<uint8_t> lost_hub(n, 0);
    for (uint32_t j = 0; j < n; ++j)
        if (!r.isKept(j) && !g.removable(j))
            for (int32_t p = parents[j]; p != kNoParent; p = parents[p]) lost_hub[p] = 1;
    for (uint32_t j = 0; j < n; ++j) {
        if (!r.isKept(j) || lost_hub[j]) continue;
        const bool leaf = reduced_children[j] == 0;
        const bool effector = g.label(j) == JointLabel::EndEffector ||
                              (g.label(j) == JointLabel::Root && g.stats().children[j] == 0);
        if (leaf != effector) problems += "joint " + std::to_string(j) + (leaf ? " became a leaf\n" : " lost its leaf status\n");
    }
    return problems;
}

}  // namespace mlod::test

namespace mlod::test {

// Thresholds that hit every level boundary exactly, just below and just above, plus a grid.
inline std::vector<float> sweepThresholds(const DropOrder& order) {
    std::vector<float> t{0.0f, 1e-7f, 1.0f};
    for (int i = 1; i < 20; ++i) t.push_back(static_cast<float>(i) / 20.0f);
    for (uint32_t l = 1; l < order.levelCount(); ++l) {
        const float v = order.levelThreshold(l);
        t.push_back(v);
        t.push_back(std::nextafter(v, 0.0f));
        t.push_back(std::nextafter(v, 1.0f));
    }
    std::vector<float> valid;
    for (float x : t)
        if (x >= 0.0f && x <= 1.0f) valid.push_back(x);
    std::sort(valid.begin(), valid.end());
    return valid;
}

// Everything a threshold sweep must satisfy: homotopy at every t, kept sets nested as t
// rises, t = 0 keeps all, t = 1 keeps exactly the non-MINOR joints, the removal rule.
inline std::string sweepProblems(const SkeletalGraph& g, const DropOrder& order, const HeldPose& held) {
    std::string problems;
    const uint32_t n = g.jointCount();
    ReducedSkeleton r, previous;
    r.resize(n);
    previous.resize(n);
    bool first = true;
    for (float t : sweepThresholds(order)) {
        if (extractReducedSkeleton(g, order, held, t, r, Logger{}) != Result::Ok) return "extraction failed\n";
        const std::string h = homotopyProblems(g, r, &order);
        if (!h.empty()) problems += "t=" + std::to_string(t) + ": " + h;
        for (uint32_t j = 0; j < n; ++j) {
            const bool expect_removed = order.removable(j) && t > 0.0f &&
                                        order.normalized(j) <= order.levelThreshold(order.levelFor(t));
            if (r.isKept(j) == expect_removed) problems += "t=" + std::to_string(t) + ": joint " + std::to_string(j) + " breaks the threshold rule\n";
            if (!first && r.isKept(j) && !previous.isKept(j)) problems += "kept sets not nested at t=" + std::to_string(t) + "\n";
        }
        uint32_t non_minor = 0;
        for (uint32_t j = 0; j < n; ++j) non_minor += !order.removable(j);
        if (t == 0.0f && r.kept_count != n) problems += "t=0 does not keep every joint\n";
        if (t == 1.0f && r.kept_count != non_minor) problems += "t=1 does not keep exactly the joints that stay\n";
        std::swap(r, previous);
        first = false;
    }
    return problems;
}
inline std::string sweepProblems(const SkeletalGraph& g, const DropOrder& order) {
    return sweepProblems(g, order, BindHeld(g).pose());
}
inline std::string sweepProblems(const SkeletonLod& lod, int32_t clip) {
    return sweepProblems(lod.graph(), lod.dropOrder(clip), lod.heldPose(clip));
}

// Joints (summed over every level) whose MST parent differs from the reduced parent.
inline uint32_t mstDisagreements(const SkeletalGraph& g, const DropOrder& order) {
    const BindHeld held(g);
    const uint32_t n = g.jointCount();
    ReducedSkeleton r;
    r.resize(n);
    std::vector<uint8_t> kept(n);
    std::vector<int32_t> mst(n);
    uint32_t differ = 0;
    for (uint32_t level = 0; level < order.levelCount(); ++level) {
        extractReducedSkeleton(g, order, held.pose(), level, r);
        for (uint32_t j = 0; j < n; ++j) kept[j] = r.isKept(j);
        minimumSpanningTreeParents(g, kept.data(), mst.data());
        for (uint32_t k = 0; k < r.kept_count; ++k) differ += mst[r.kept[k]] != r.parentOriginal(k);
    }
    return differ;
}

}  // namespace mlod::test
