#include "mlod/motion/motion_keys.hpp"

#include <algorithm>

#include "motion/interpolate.hpp"

namespace mlod {
namespace {

void copyTiming(const Clip& clip, uint32_t joint_count, MotionKeys& out) {
    out.joint_count = joint_count;
    out.first_key_time = clip.first_key_time;
    out.sample_rate = clip.sample_rate;
    out.duration = clip.duration;
}

}  // namespace

Result buildLevelKeys(const MotionTree& tree, const Clip& clip, uint32_t level, const Logger& log, MotionKeys& out) {
    if (tree.key_count != clip.key_count || clip.keys.size() != static_cast<size_t>(tree.key_count) * tree.joint_count)
        return fail(log, Result::InvalidArgument, "motion level of clip '%s': the clip is not the one the tree was built from",
                    clip.name.c_str());
    if (level >= tree.levelCount())
        return fail(log, Result::InvalidArgument, "motion level %u of clip '%s' is out of range (levels 0..%u)", level,
                    clip.name.c_str(), tree.levelCount() - 1);
    const uint32_t joints = tree.joint_count;
    const uint32_t kept = tree.keyCountAt(level);
    copyTiming(clip, joints, out);
    out.level = level;
    out.positions.clear();
    out.keys.clear();
    out.positions.reserve(kept);
    out.keys.reserve(static_cast<size_t>(kept) * joints);
    for (uint32_t k = 0; k < tree.key_count; ++k) {
        if (!tree.keptAt(k, level)) continue;
        out.positions.push_back(static_cast<float>(k));
        const Transform* src = clip.keys.data() + static_cast<size_t>(k) * joints;
        out.keys.insert(out.keys.end(), src, src + joints);
    }
    return Result::Ok;
}

Result buildUniformKeys(const Clip& clip, uint32_t joint_count, uint32_t key_count, const Logger& log,
                        MotionKeys& out) {
    const uint32_t n = clip.key_count;
    if (n == 0 || clip.keys.size() != static_cast<size_t>(n) * joint_count)
        return fail(log, Result::InvalidArgument, "uniform resampling of clip '%s': the clip does not match %u joints",
                    clip.name.c_str(), joint_count);
    const uint32_t min_keys = n < 2 ? n : 2u;
    if (key_count < min_keys || key_count > n)
        return fail(log, Result::InvalidArgument, "uniform resampling of clip '%s': %u keys is outside %u..%u",
                    clip.name.c_str(), key_count, min_keys, n);
    copyTiming(clip, joint_count, out);
    out.level = kNotATreeLevel;
    out.positions.resize(key_count);
    out.keys.resize(static_cast<size_t>(key_count) * joint_count);
    for (uint32_t i = 0; i < key_count; ++i) {
        // The last key lands exactly on the source's last key.
        const float u = i + 1 == key_count ? static_cast<float>(n - 1)
                                           : static_cast<float>(static_cast<double>(i) * (n - 1) / (key_count - 1));
        out.positions[i] = u;
        const uint32_t k0 = std::min(static_cast<uint32_t>(u), n - 1);
        const float f = u - static_cast<float>(k0);
        Transform* dst = out.keys.data() + static_cast<size_t>(i) * joint_count;
        const Transform* a = clip.keys.data() + static_cast<size_t>(k0) * joint_count;
        if (f == 0.0f || k0 + 1 >= n) {
            std::copy(a, a + joint_count, dst);
        } else {
            motion_detail::blendRows(a, a + joint_count, f, joint_count, false, dst);
        }
    }
    return Result::Ok;
}

}  // namespace mlod
