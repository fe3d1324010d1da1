// An independent measure of what a crowd frame shows (BM_CrowdError's max_px): the frame's
// characters are re-created in a full-detail context at the same clip times, and each
// character's displayed mesh (its last skinned output, kept while update-rate LoD holds its
// pose, at its current index buffer) is compared with full detail by the fidelity module's
// symmetric surface distance, projected at the character's distance with the frame's camera.
// Runs outside the timed loop.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/fidelity/surface_distance.hpp"
#include "mlod/runtime/crowd_context.hpp"

namespace mlod::bench {

struct ShownMesh {
    std::vector<float> positions;
    std::vector<uint32_t> indices;
};

inline void showCharacter(const CrowdContext& ctx, CharacterId id, std::vector<unsigned char>& scratch, ShownMesh& m) {
    const uint32_t nv = ctx.vertexBufferSize();
    m.positions.resize(static_cast<size_t>(nv) * 3);
    SkinningOutput o;
    o.positions = m.positions.data();
    ctx.skin(id, scratch.data(), scratch.size(), o, nv);
    m.indices.resize(static_cast<size_t>(ctx.asset()->mesh().source_triangle_count) * 3);
    size_t written = 0;
    ctx.writeIndices(id, m.indices.data(), m.indices.size(), &written);
    m.indices.resize(written);
}

// A GPU-skinning host's view: the type's vertex buffer skinned (reference linear blend) with the
// character's current palette (extrapolated while held), at its current index buffer. Reads the
// palette only, so the context's CPU-skinned mark (skin) is not touched.
inline void showPalette(const CrowdContext& ctx, CharacterId id, ShownMesh& m) {
    const SkinnedMesh& mesh = ctx.asset()->mesh().vertices;
    m.positions.resize(static_cast<size_t>(mesh.vertexCount()) * 3);
    const Mat4* palette = nullptr;
    ctx.palette(id, &palette);
    skinMesh(mesh, palette, reinterpret_cast<Vec3*>(m.positions.data()), nullptr);
    m.indices.resize(static_cast<size_t>(ctx.asset()->mesh().source_triangle_count) * 3);
    size_t written = 0;
    ctx.writeIndices(id, m.indices.data(), m.indices.size(), &written);
    m.indices.resize(written);
}

inline PosedMesh posedOf(const ShownMesh& m) {
    PosedMesh p;
    p.positions = reinterpret_cast<const Vec3*>(m.positions.data());
    p.vertex_count = static_cast<uint32_t>(m.positions.size() / 3);
    p.indices = m.indices.data();
    p.triangle_count = static_cast<uint32_t>(m.indices.size() / 3);
    return p;
}

// Runs `frames` more frames of `ctx` (keeping each character's shown mesh as a host would),
// then returns the largest projected error in pixels over every `stride`-th character (slots
// are in golden-ratio order of distance, so any stride samples the whole range; -1 on failure).
inline double measureShownErrorPx(CrowdContext& ctx, const std::vector<CharacterId>& ids, const CrowdFrame& frame,
                                  const CrowdContextOptions& options, uint32_t frames = 8, uint32_t stride = 4,
                                  bool gpu_host = false) {
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    std::vector<ShownMesh> shown(ids.size());
    for (uint32_t f = 0; f < frames; ++f) {
        if (!ok(ctx.beginFrame(frame)) || !ok(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size())))
            return -1.0;
        for (size_t i = 0; i < ids.size(); ++i) {
            CharacterLod lod;
            ctx.characterLod(ids[i], &lod);
            if (gpu_host) {
                if (f + 1 == frames && i % stride == 0) showPalette(ctx, ids[i], shown[i]);
            } else if (lod.updated || f == 0) {
                showCharacter(ctx, ids[i], scratch, shown[i]);
            }
        }
    }
    CrowdContextOptions full_options = options;
    full_options.lod_layers = 0;
    full_options.max_update_interval = 1;
    CrowdContext full;
    if (!ok(full.create(*ctx.asset(), full_options, Logger{}))) return -1.0;
    std::vector<CharacterId> full_ids(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
        CharacterDesc d;
        ctx.character(ids[i], &d);
        if (!ok(full.spawn(d, &full_ids[i]))) return -1.0;
    }
    CrowdFrame still = frame;
    still.dt = 0.0f;  // the same clip times as the LoD context's last frame
    std::vector<unsigned char> full_scratch(full.scratchBytes());
    if (!ok(full.beginFrame(still)) ||
        !ok(full.updateRange(0, full.slotCount(), full_scratch.data(), full_scratch.size())))
        return -1.0;
    SurfaceDistanceScratch distance_scratch;
    SamplingOptions sampling;
    sampling.samples = 1024;
    double worst = 0.0;
    ShownMesh reference;
    for (size_t i = 0; i < ids.size(); i += stride) {
        if (gpu_host) showPalette(full, full_ids[i], reference);
        else showCharacter(full, full_ids[i], full_scratch, reference);
        SurfaceDistance sd;
        if (!ok(symmetricDistance(posedOf(shown[i]), posedOf(reference), sampling, Logger{}, distance_scratch, sd)))
            return -1.0;
        CharacterDesc d;
        ctx.character(ids[i], &d);
        const double distance = std::max(1e-3f, glm::length(d.position - frame.camera.eye));
        const double px = sd.max * frame.camera.viewport_height /
                          (2.0 * std::tan(0.5 * frame.camera.vertical_fov) * distance);
        worst = std::max(worst, px);
    }
    return worst;
}

}  // namespace mlod::bench
