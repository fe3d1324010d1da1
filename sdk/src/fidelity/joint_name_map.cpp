#include "mlod/fidelity/joint_name_map.hpp"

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

int32_t findByName(const Skeleton& s, const String& name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (s.names[j] == name) return static_cast<int32_t>(j);
    return -1;
}

void applyPalette(const void* user, float, const Mat4* original_model, Mat4* out_palette) {
    const JointNameMap& map = *static_cast<const JointNameMap*>(user);
    for (size_t c = 0; c < map.original_joint.size(); ++c)
        out_palette[c] = original_model[map.original_joint[c]] * map.offset[c];
}

}  // namespace

Result mapJointsByName(const Skeleton& original, const Skeleton& candidate, const Logger& log, JointNameMap& out) {
    Result r = checkHierarchy(original, "original", log);
    if (!ok(r)) return r;
    if (!ok(r = checkHierarchy(candidate, "candidate", log))) return r;
    const uint32_t n = candidate.jointCount();
    Array<int32_t> driver(n, -1);
    uint32_t by_name = 0, by_ancestor = 0;
    for (uint32_t c = 0; c < n; ++c) {
        // Unnamed joints cannot be matched; they follow their parent like any other missing joint.
        const int32_t o = candidate.names[c].empty() ? -1 : findByName(original, candidate.names[c]);
        if (o >= 0) {
            driver[c] = o;
            ++by_name;
        } else if (candidate.parents[c] != kNoParent && driver[candidate.parents[c]] >= 0) {
            driver[c] = driver[candidate.parents[c]];  // parents come first: already resolved
            ++by_ancestor;
        } else {
            return fail(log, Result::NotFound,
                        "candidate joint %u '%s' has no joint of that name in the original and no matched ancestor", c,
                        candidate.names[c].c_str());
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
    out.matched_to_ancestor = by_ancestor;
    return Result::Ok;
}

PaletteSource paletteFromJointNameMap(const JointNameMap& map) noexcept {
    PaletteSource s;
    s.fn = applyPalette;
    s.user = &map;
    s.palette_size = static_cast<uint32_t>(map.original_joint.size());
    return s;
}

}  // namespace mlod
