#include "mlod/fidelity/joint_name_map.hpp"

#include <algorithm>

namespace mlod {
namespace {

Result checkHierarchy(const Skeleton& s, const char* what, const Logger& log) {
    const size_t n = s.parents.size();
    if (s.names.size() != n || s.bind_local.size() != n || s.inverse_bind.size() != n)
        return fail(log, Result::InvalidArgument, "%s: skeleton arrays disagree in size", what);
    for (size_t j = 0; j < n; ++j)
        if (s.parents[j] != kNoParent && (s.parents[j] < 0 || static_cast<size_t>(s.parents[j]) >= j))
            return fail(log, Result::InvalidArgument, "%s: joint %zu has parent %d (parents must come first)", what, j,
                        s.parents[j]);
    return Result::Ok;
}

// A name identifies a joint when the file gave it (named null: every name is the file's) and
// no other joint of the skeleton has it. The glTF importer labels an unnamed node "node<N>" by
// its index, which another tool's file (nodes renumbered) gives to a different joint.
Array<uint8_t> identifyingNames(const Skeleton& s, const uint8_t* named) {
    const uint32_t n = s.jointCount();
    Array<uint8_t> usable(n, 0);
    for (uint32_t j = 0; j < n; ++j) {
        if ((named && !named[j]) || s.names[j].empty()) continue;
        usable[j] = 1;
        for (uint32_t k = 0; k < n && usable[j]; ++k)
            if (k != j && s.names[k] == s.names[j]) usable[j] = 0;  // n is bounded by the joint limit
    }
    return usable;
}

int32_t findByName(const Skeleton& s, const Array<uint8_t>& usable, const String& name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (usable[j] && s.names[j] == name) return static_cast<int32_t>(j);
    return -1;
}

bool allSet(const Array<uint8_t>& flags) {
    for (const uint8_t f : flags)
        if (!f) return false;
    return true;
}

void applyPalette(const void* user, float, const Mat4* original_model, Mat4* out_palette) {
    const JointNameMap& map = *static_cast<const JointNameMap*>(user);
    for (size_t c = 0; c < map.original_joint.size(); ++c)
        out_palette[c] = original_model[map.original_joint[c]] * map.offset[c];
}

}  // namespace

Result mapJoints(const Skeleton& original, const uint8_t* original_named, const Skeleton& candidate,
                 const uint8_t* candidate_named, const Logger& log, JointNameMap& out) {
    Result r = checkHierarchy(original, "original", log);
    if (!ok(r)) return r;
    if (!ok(r = checkHierarchy(candidate, "candidate", log))) return r;
    const uint32_t n = candidate.jointCount();
    const Array<uint8_t> usable_original = identifyingNames(original, original_named);
    const Array<uint8_t> usable_candidate = identifyingNames(candidate, candidate_named);
    // Names that leave some joint unidentified, over the same hierarchy: the skin's joint order
    // (which tools keep) identifies each joint instead.
    const bool by_order = !(allSet(usable_original) && allSet(usable_candidate)) && original.jointCount() == n &&
                          std::equal(original.parents.begin(), original.parents.end(), candidate.parents.begin());
    Array<int32_t> driver(n, -1);
    uint32_t by_name = 0, by_ancestor = 0;
    for (uint32_t c = 0; c < n; ++c) {
        // An unidentified joint follows its parent like any other missing joint.
        const int32_t o = by_order                ? static_cast<int32_t>(c)
                          : usable_candidate[c] ? findByName(original, usable_original, candidate.names[c])
                                                : -1;
        if (o >= 0) {
            driver[c] = o;
            by_name += !by_order;
        } else if (candidate.parents[c] != kNoParent && driver[candidate.parents[c]] >= 0) {
            driver[c] = driver[candidate.parents[c]];  // parents come first: already resolved
            ++by_ancestor;
        } else {
            return fail(log, Result::NotFound,
                        "candidate joint %u '%s' has no joint of that name in the original and no matched ancestor%s",
                        c, candidate.names[c].c_str(),
                        usable_candidate[c] ? "" : " (its name is not its own: unnamed in the file, or shared)");
        }
    }
    Array<Mat4> bind_original(original.jointCount()), bind_candidate(n);
    bindModelMatrices(original, bind_original.data());
    bindModelMatrices(candidate, bind_candidate.data());
    out.original_joint.assign(driver.begin(), driver.end());
    out.offset.resize(n);
    for (uint32_t c = 0; c < n; ++c)
        out.offset[c] = glm::inverse(bind_original[driver[c]]) * bind_candidate[c] * candidate.inverse_bind[c];
    out.matched_by_name = by_name;
    out.matched_by_order = by_order ? n : 0;
    out.matched_to_ancestor = by_ancestor;
    return Result::Ok;
}

Result mapJointsByName(const Skeleton& original, const Skeleton& candidate, const Logger& log, JointNameMap& out) {
    return mapJoints(original, nullptr, candidate, nullptr, log, out);
}

PaletteSource paletteFromJointNameMap(const JointNameMap& map) noexcept {
    PaletteSource s;
    s.fn = applyPalette;
    s.user = &map;
    s.palette_size = static_cast<uint32_t>(map.original_joint.size());
    return s;
}

}  // namespace mlod
