// Every clip as a glTF animation: LINEAR samplers, one per animated joint and path,
// over the clip's uniform key times (first_key_time + k / sample_rate).
#include <vector>

#include "io/export/gltf_builder.hpp"

namespace mlod::exporter {
namespace {

enum class Path { Translation, Rotation, Scale };

bool keysEqualBind(const Clip& clip, uint32_t joint, uint32_t joint_count, const Transform& bind, Path path) {
    for (uint32_t k = 0; k < clip.key_count; ++k) {
        const Transform& t = clip.key(k, joint, joint_count);
        const bool same = path == Path::Translation ? t.translation == bind.translation
                          : path == Path::Rotation  ? t.rotation == bind.rotation
                                                    : t.scale == bind.scale;
        if (!same) return false;
    }
    return true;
}

int addOutput(GltfBuilder& b, const Clip& clip, uint32_t joint, uint32_t joint_count, Path path) {
    const uint32_t n = clip.key_count;
    if (path == Path::Rotation) {
        // Keep consecutive keys in one hemisphere so every player's slerp takes the short arc,
        // as mlod's own sampler does.
        std::vector<Quat> q(n);
        for (uint32_t k = 0; k < n; ++k) {
            q[k] = unitQuat(clip.key(k, joint, joint_count).rotation);
            if (k > 0 && glm::dot(q[k], q[k - 1]) < 0.0f) q[k] = -q[k];
        }
        return b.addQuats(q.data(), n);
    }
    std::vector<Vec3> v(n);
    for (uint32_t k = 0; k < n; ++k) {
        const Transform& t = clip.key(k, joint, joint_count);
        v[k] = path == Path::Translation ? t.translation : t.scale;
    }
    return b.addVec3(v.data(), n, 0, false);
}

const char* pathName(Path p) {
    return p == Path::Translation ? "translation" : p == Path::Rotation ? "rotation" : "scale";
}

}  // namespace

void addAnimations(GltfBuilder& b, const Asset& asset, const ExportOptions& options) {
    const uint32_t joint_count = asset.skeleton.jointCount();
    for (const Clip& clip : asset.clips) {
        std::vector<float> times(clip.key_count);
        for (uint32_t k = 0; k < clip.key_count; ++k) times[k] = clip.keyTime(k);
        const int input = b.addScalars(times.data(), times.size(), true);

        tinygltf::Animation anim;
        anim.name = utf8Sanitized(clip.name.c_str());
        for (uint32_t j = 0; j < joint_count; ++j) {
            for (Path path : {Path::Translation, Path::Rotation, Path::Scale}) {
                const bool constant = keysEqualBind(clip, j, joint_count, asset.skeleton.bind_local[j], path);
                // glTF needs at least one channel per animation: keep the first root's translation.
                const bool keep_anyway = anim.channels.empty() && j + 1 == joint_count && path == Path::Scale;
                if (options.omit_constant_channels && constant && !keep_anyway) continue;
                const Path written = keep_anyway && constant ? Path::Translation : path;
                const uint32_t joint = keep_anyway && constant ? 0 : j;

                tinygltf::AnimationSampler sampler;
                sampler.input = input;
                sampler.output = addOutput(b, clip, joint, joint_count, written);
                sampler.interpolation = "LINEAR";
                anim.samplers.push_back(std::move(sampler));

                tinygltf::AnimationChannel channel;
                channel.sampler = static_cast<int>(anim.samplers.size() - 1);
                channel.target_node = static_cast<int>(joint);
                channel.target_path = pathName(written);
                anim.channels.push_back(std::move(channel));
            }
        }
        b.model().animations.push_back(std::move(anim));
    }
}

}  // namespace mlod::exporter
