// The writer's input: the shared 4-influence vertex buffer and the checks on it.
#include <algorithm>
#include <cmath>

#include "mlod/io/export.hpp"

namespace mlod {

uint32_t fillExportVertices(const SkinnedMesh& mesh, LodExportData& out) {
    const uint32_t n = mesh.vertexCount();
    out.positions.assign(mesh.positions.begin(), mesh.positions.end());
    out.normals.clear();
    for (const Vec3& nrm : mesh.normals) {
        const float len = glm::length(nrm);
        out.normals.push_back(len > 0.0f && isFinite(len) ? nrm / len : Vec3(0.0f, 1.0f, 0.0f));
    }
    out.uv0.assign(mesh.uv0.begin(), mesh.uv0.end());
    out.joints.assign(static_cast<size_t>(n) * kExportInfluences, 0);
    out.weights.assign(static_cast<size_t>(n) * kExportInfluences, 0.0f);
    uint32_t truncated = 0;
    for (uint32_t v = 0; v < n; ++v) {
        // The core keeps slots sorted largest first, so the first four are the four largest.
        const uint16_t* src_j = &mesh.joints[static_cast<size_t>(v) * kMaxInfluences];
        const float* src_w = &mesh.weights[static_cast<size_t>(v) * kMaxInfluences];
        uint16_t* dst_j = &out.joints[static_cast<size_t>(v) * kExportInfluences];
        float* dst_w = &out.weights[static_cast<size_t>(v) * kExportInfluences];
        for (uint32_t s = 0; s < kExportInfluences; ++s) {
            dst_j[s] = src_w[s] > 0.0f ? src_j[s] : 0;
            dst_w[s] = src_w[s];
        }
        bool lost = false;
        for (uint32_t s = kExportInfluences; s < kMaxInfluences; ++s) lost |= src_w[s] > 0.0f;
        truncated += lost;
        if (lost) normalizeExportWeights(dst_w);
    }
    return truncated;
}

void normalizeExportWeights(float* w) noexcept {
    float sum = 0.0f;
    for (uint32_t s = 0; s < kExportInfluences; ++s) sum += w[s];
    if (!(sum > 0.0f)) return;
    for (uint32_t s = 0; s < kExportInfluences; ++s) w[s] /= sum;
    // The rounding left over goes to the largest weight, so the sum is 1 to the float ulp.
    uint32_t largest = 0;
    for (uint32_t s = 1; s < kExportInfluences; ++s)
        if (w[s] > w[largest]) largest = s;
    float rest = 1.0f;
    for (uint32_t s = 0; s < kExportInfluences; ++s)
        if (s != largest) rest -= w[s];
    w[largest] = rest;
}

Result validateLodExportData(const LodExportData& d, uint32_t joint_count, const char* context, const Logger& log) {
    const char* ctx = context ? context : "(export)";
    const uint32_t n = d.vertexCount();
    if (n == 0) return fail(log, Result::InvalidArgument, "%s: the LoD data has no vertices", ctx);
    if ((!d.normals.empty() && d.normals.size() != n) || (!d.uv0.empty() && d.uv0.size() != n) ||
        d.joints.size() != static_cast<size_t>(n) * kExportInfluences ||
        d.weights.size() != static_cast<size_t>(n) * kExportInfluences)
        return fail(log, Result::InvalidArgument,
                    "%s: vertex arrays disagree on the vertex count %u (joints and weights need 4 per vertex)", ctx, n);
    for (uint32_t v = 0; v < n; ++v) {
        if (!isFinite(d.positions[v]))
            return fail(log, Result::InvalidArgument, "%s: vertex %u has a non-finite position", ctx, v);
        if (!d.normals.empty()) {
            const Vec3 nrm = d.normals[v];
            if (!isFinite(nrm) || std::fabs(glm::dot(nrm, nrm) - 1.0f) > 1e-3f)
                return fail(log, Result::InvalidArgument, "%s: vertex %u has a normal that is not unit length", ctx, v);
        }
        if (!d.uv0.empty() && !(isFinite(d.uv0[v].x) && isFinite(d.uv0[v].y)))
            return fail(log, Result::InvalidArgument, "%s: vertex %u has a non-finite texture coordinate", ctx, v);
        float sum = 0.0f;
        for (uint32_t s = 0; s < kExportInfluences; ++s) {
            const size_t i = static_cast<size_t>(v) * kExportInfluences + s;
            const float w = d.weights[i];
            if (!isFinite(w) || w < 0.0f)
                return fail(log, Result::InvalidArgument, "%s: vertex %u has a negative or non-finite weight", ctx, v);
            if (d.joints[i] >= joint_count)
                return fail(log, Result::InvalidArgument, "%s: vertex %u uses joint %u but the skeleton has %u joints",
                            ctx, v, d.joints[i], joint_count);
            for (uint32_t t = 0; t < s; ++t)
                if (w > 0.0f && d.weights[i - s + t] > 0.0f && d.joints[i - s + t] == d.joints[i])
                    return fail(log, Result::InvalidArgument, "%s: vertex %u names joint %u twice", ctx, v,
                                d.joints[i]);
            sum += w;
        }
        // The core's own tolerance; the writer renormalizes what it writes to the float ulp.
        if (std::fabs(sum - 1.0f) > 1e-4f)
            return fail(log, Result::InvalidArgument, "%s: vertex %u weights sum to %.9g, not 1", ctx, v, sum);
    }
    if (d.levels.empty()) return fail(log, Result::InvalidArgument, "%s: no LoD level to write", ctx);
    for (size_t l = 0; l < d.levels.size(); ++l) {
        const LodExportLevel& level = d.levels[l];
        const size_t triangles = level.indices.size() / 3;
        if (level.indices.empty() || level.indices.size() % 3 != 0)
            return fail(log, Result::InvalidArgument, "%s: level %zu has %zu indices (a positive multiple of 3 needed)",
                        ctx, l, level.indices.size());
        for (size_t i = 0; i < level.indices.size(); ++i)
            if (level.indices[i] >= n)
                return fail(log, Result::InvalidArgument, "%s: level %zu index %zu is %u, past the %u vertices", ctx, l,
                            i, level.indices[i], n);
        if (!(level.ratio > 0.0f && level.ratio <= 1.0f))
            return fail(log, Result::InvalidArgument, "%s: level %zu ratio %g is outside (0, 1]", ctx, l,
                        static_cast<double>(level.ratio));
        const float hint = level.screen_coverage;
        if (!(hint >= 0.0f && hint <= 1.0f))
            return fail(log, Result::InvalidArgument, "%s: level %zu screen coverage %g is outside [0, 1]", ctx, l,
                        static_cast<double>(hint));
        if (l > 0 && !(hint < d.levels[l - 1].screen_coverage))
            return fail(log, Result::InvalidArgument,
                        "%s: level %zu screen coverage %g is not below level %zu's %g (coarser levels draw smaller)",
                        ctx, l, static_cast<double>(hint), l - 1, static_cast<double>(d.levels[l - 1].screen_coverage));
        size_t next = 0;
        for (const MaterialRange& r : level.materials) {
            if (r.material > kMaxExportMaterial)
                return fail(log, Result::InvalidArgument, "%s: level %zu material %d is past %d", ctx, l, r.material,
                            kMaxExportMaterial);
            if (r.first_triangle != next || r.triangle_count > triangles - next)
                return fail(log, Result::InvalidArgument, "%s: level %zu material ranges do not tile its triangles", ctx,
                            l);
            next += r.triangle_count;
        }
        if (!level.materials.empty() && next != triangles)
            return fail(log, Result::InvalidArgument, "%s: level %zu material ranges do not cover its %zu triangles",
                        ctx, l, triangles);
    }
    return Result::Ok;
}

}  // namespace mlod

namespace mlod {

float screenCoverageForError(float error_m, float radius_m, const CoverageCamera& camera) noexcept {
    if (!(error_m > 0.0f)) return 1.0f;
    // At distance d a pixel spans 2 tan(fov/2) d / H and the sphere's projected radius is
    // H r / (2 tan(fov/2) d): the error is T pixels where that radius is r T / e pixels.
    const double disc = static_cast<double>(radius_m) * camera.pixel_tolerance / error_m;
    const double coverage = kPi * disc * disc / (static_cast<double>(camera.viewport_width) * camera.viewport_height);
    return coverage >= 1.0 || !(coverage == coverage) ? 1.0f : static_cast<float>(coverage);
}

}  // namespace mlod
