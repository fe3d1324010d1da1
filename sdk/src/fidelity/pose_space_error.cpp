#include "mlod/fidelity/pose_space_error.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/core/pose.hpp"

namespace mlod {
namespace {

Result checkSkeleton(const Skeleton& s, const char* what, const Logger& log) {
    const size_t n = s.parents.size();
    if (s.bind_local.size() != n || s.inverse_bind.size() != n)
        return fail(log, Result::InvalidArgument, "%s: skeleton arrays disagree (%zu parents, %zu bind poses, %zu inverse binds)",
                    what, n, s.bind_local.size(), s.inverse_bind.size());
    for (size_t j = 0; j < n; ++j)
        if (s.parents[j] != kNoParent && (s.parents[j] < 0 || static_cast<size_t>(s.parents[j]) >= j))
            return fail(log, Result::InvalidArgument, "%s: joint %zu has parent %d (parents must come first)", what, j,
                        s.parents[j]);
    return Result::Ok;
}

Result checkMesh(const SkinnedMesh& m, uint32_t palette_size, const char* what, const Logger& log) {
    const size_t slots = static_cast<size_t>(m.vertexCount()) * kMaxInfluences;
    if (m.vertexCount() == 0) return fail(log, Result::InvalidArgument, "%s: the mesh has no vertices", what);
    if (m.joints.size() != slots || m.weights.size() != slots)
        return fail(log, Result::InvalidArgument, "%s: influence arrays hold %zu/%zu slots, expected %zu", what,
                    m.joints.size(), m.weights.size(), slots);
    if (m.indices.size() % 3 != 0)
        return fail(log, Result::InvalidArgument, "%s: %zu indices is not a triangle list", what, m.indices.size());
    for (size_t i = 0; i < slots; ++i)
        if (m.weights[i] != 0.0f && m.joints[i] >= palette_size)
            return fail(log, Result::InvalidArgument, "%s: vertex %zu uses joint %u but the palette has %u matrices",
                        what, i / kMaxInfluences, m.joints[i], palette_size);
    PosedMesh bind{m.positions.data(), m.vertexCount(), m.indices.data(), m.triangleCount()};
    return validatePosedMesh(bind, what, log);
}

Result checkCharacter(const Character& c, const Clip* clip, const char* what, const Logger& log) {
    if (!c.mesh) return fail(log, Result::InvalidArgument, "%s: no mesh", what);
    if (c.palette.fn) return checkMesh(*c.mesh, c.palette.palette_size, what, log);
    if (!c.skeleton) return fail(log, Result::InvalidArgument, "%s: no skeleton and no palette source", what);
    Result r = checkSkeleton(*c.skeleton, what, log);
    if (!ok(r)) return r;
    const uint32_t joints = c.skeleton->jointCount();
    if (clip && clip->keys.size() != static_cast<size_t>(clip->key_count) * joints)
        return fail(log, Result::InvalidArgument,
                    "%s: the clip holds %zu transforms, not %u keys x %u joints (another skeleton needs a palette source)",
                    what, clip->keys.size(), clip->key_count, joints);
    return checkMesh(*c.mesh, joints, what, log);
}

double diagonal(const Array<Vec3>& points) {
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const glm::dvec3 d = glm::dvec3(hi) - glm::dvec3(lo);
    return std::sqrt(glm::dot(d, d));
}

// Per-frame buffers of one character.
struct PosedBuffers {
    Array<Transform> locals;
    Array<Mat4> model, palette;
    Array<Vec3> positions;
};

void poseModel(const Skeleton& s, const Clip* clip, float time, PosedBuffers& b) {
    const uint32_t n = s.jointCount();
    b.locals.resize(n);
    b.model.resize(n);
    if (clip && clip->key_count > 0) sampleClip(*clip, n, time, false, b.locals.data());
    else std::copy(s.bind_local.begin(), s.bind_local.end(), b.locals.begin());
    localToModel(s, b.locals.data(), b.model.data());
}

PosedMesh skin(const Character& c, const Clip* clip, float time, const Mat4* original_model, PosedBuffers& b) {
    if (c.palette.fn) {
        b.palette.resize(c.palette.palette_size);
        c.palette.fn(c.palette.user, time, original_model, b.palette.data());
    } else {
        if (!original_model) poseModel(*c.skeleton, clip, time, b);
        b.palette.resize(c.skeleton->jointCount());
        skinningPalette(*c.skeleton, original_model ? original_model : b.model.data(), b.palette.data());
    }
    b.positions.resize(c.mesh->vertexCount());
    skinMesh(*c.mesh, b.palette.data(), b.positions.data(), nullptr);
    return PosedMesh{b.positions.data(), c.mesh->vertexCount(), c.mesh->indices.data(), c.mesh->triangleCount()};
}

}  // namespace

uint32_t sampledFrameCount(uint32_t key_count, uint32_t max_frames) noexcept {
    if (key_count == 0) return 1;
    return max_frames == 0 ? key_count : std::min(key_count, max_frames);
}

uint32_t sampledKey(uint32_t i, uint32_t frames, uint32_t key_count) noexcept {
    if (frames <= 1 || key_count <= 1) return 0;
    const uint64_t span = key_count - 1, steps = frames - 1;
    return static_cast<uint32_t>((i * span + steps / 2) / steps);  // rounded, so both ends are kept
}

Result poseSpaceError(const Character& original, const Character& candidate, const Clip* clip,
                      const PoseSpaceOptions& options, const Logger& log, PoseSpaceError& out) {
    if (!original.skeleton)
        return fail(log, Result::InvalidArgument, "original: a skeleton is required (its clip poses both characters)");
    Result r = checkCharacter(original, clip, "original", log);
    if (!ok(r)) return r;
    if (!ok(r = checkCharacter(candidate, clip, "candidate", log))) return r;
    if (clip && clip->key_count > 0 && !(clip->sample_rate > 0.0f && isFinite(clip->sample_rate)))
        return fail(log, Result::InvalidArgument, "clip '%s': sample rate %g is not positive", clip->name.c_str(),
                    clip->sample_rate);

    const uint32_t key_count = clip ? clip->key_count : 0;
    const uint32_t frames = sampledFrameCount(key_count, options.max_frames);
    PosedBuffers ob, cb;
    SurfaceDistanceScratch scratch;
    PoseSpaceError e;
    e.frames = frames;
    e.original_triangles = original.mesh->triangleCount();
    e.candidate_triangles = candidate.mesh->triangleCount();
    e.diag = diagonal(original.mesh->positions);
    poseModel(*original.skeleton, nullptr, 0.0f, ob);  // no clip: the rest pose
    skin(original, nullptr, 0.0f, ob.model.data(), ob);
    e.rest_diag = diagonal(ob.positions);
    double sum_squared = 0.0;
    uint64_t samples = 0;
    for (uint32_t f = 0; f < frames; ++f) {
        const float time = key_count > 0 ? clip->keyTime(sampledKey(f, frames, key_count)) : 0.0f;
        poseModel(*original.skeleton, clip, time, ob);
        const PosedMesh a = skin(original, clip, time, ob.model.data(), ob);
        const PosedMesh b = skin(candidate, clip, time, candidate.palette.fn ? ob.model.data() : nullptr, cb);
        if (!ok(r = validatePosedMesh(a, "original (posed)", log)) || !ok(r = validatePosedMesh(b, "candidate (posed)", log)))
            return fail(log, r, "clip '%s' at %g s: posing gives non-finite positions", clip ? clip->name.c_str() : "", time);
        SurfaceDistance d;
        if (!ok(r = symmetricDistance(a, b, options.sampling, log, scratch, d)))
            return fail(log, r, "frame at %g s: the posed meshes cannot be compared", time);
        sum_squared += d.a_to_b.sum_squared + d.b_to_a.sum_squared;
        samples += static_cast<uint64_t>(d.a_to_b.samples) + d.b_to_a.samples;
        if (f == 0 || d.max > e.max) {
            e.max = d.max;
            e.worst_frame = f;
            e.worst_frame_time = time;
        }
    }
    e.rms = samples > 0 ? std::sqrt(sum_squared / static_cast<double>(samples)) : 0.0;
    e.rms_rel = e.diag > 0.0 ? e.rms / e.diag : 0.0;
    e.max_rel = e.diag > 0.0 ? e.max / e.diag : 0.0;
    out = e;
    return Result::Ok;
}

}  // namespace mlod
