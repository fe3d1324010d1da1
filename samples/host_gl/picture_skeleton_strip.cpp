#include <algorithm>
#include <cstdio>

#include "pictures.hpp"
#include "strip_common.hpp"

// One pose at several skeleton levels (the skeleton layer's kept sets for the clip), kept
// joints as dots and bones (kept joint to its kept parent) as lines over the mesh skinned
// with that level's palette; removed joints as small grey dots.
bool writeSkeletonStripPicture(const PictureJob& job, std::string& error) {
    const CharacterType& type = job.types[0];
    Crowd posed;
    if (!poseOneCharacter(type, posed, 1, error)) return false;
    const uint32_t joints = type.info.joint_count;
    std::vector<float> inverse_bind;
    std::vector<int32_t> parents;
    if (!readSkeleton(type.asset, inverse_bind, parents, error)) return false;

    mlod_skeleton_lod_desc desc;
    MLOD_INIT(&desc);
    mlod_skeleton_lod* lod = nullptr;
    mlod_reduced_skeleton* reduced = nullptr;
    mlod_result r = mlod_skeleton_lod_create(type.asset, &desc, MLOD_HEADER_VERSION, &lod);
    if (r == MLOD_OK) r = mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced);
    if (r != MLOD_OK) {
        error = std::string("skeleton layer: ") + mlod_result_string(r);
        mlod_skeleton_lod_destroy(lod);
        return false;
    }
    const int32_t clip = int32_t(type.clip);
    // The distinct levels along the threshold, each with the first threshold reaching it.
    std::vector<std::pair<uint32_t, float>> levels;
    for (int i = 0; i <= 100; ++i) {
        uint32_t level = 0;
        const float t = float(i) / 100.0f;
        if (mlod_reduced_skeleton_extract(reduced, clip, t) != MLOD_OK) continue;
        mlod_reduced_skeleton_get_joints(reduced, joints, nullptr, nullptr, nullptr, nullptr, &level);
        if (levels.empty() || levels.back().first != level) levels.push_back({level, t});
    }
    // At most five of them, the finest and the coarsest included.
    std::vector<std::pair<uint32_t, float>> shown;
    const size_t n = std::min<size_t>(5, levels.size());
    for (size_t i = 0; i < n; ++i) shown.push_back(levels[n > 1 ? i * (levels.size() - 1) / (n - 1) : 0]);

    Renderer& rr = *job.renderer;
    const int w = 320, h = 460;
    std::vector<Image> panels;
    std::vector<std::string> captions;
    std::vector<float> palette(16 * size_t(joints));
    std::vector<uint16_t> kept(joints);
    std::vector<int32_t> kept_parents(joints);
    V3 lo, hi;
    VertexArrays vertices;
    if (!readVertices(type.built.get(), vertices, error)) return false;
    const float time = 0.4f;
    bool ok = true;
    for (const auto& [level, t] : shown) {
        uint32_t kept_count = 0;
        r = mlod_reduced_skeleton_extract(reduced, clip, t);
        if (r == MLOD_OK)
            r = mlod_reduced_skeleton_get_joints(reduced, joints, kept.data(), kept_parents.data(), nullptr,
                                                 &kept_count, nullptr);
        if (r == MLOD_OK)
            r = mlod_reduced_skeleton_evaluate_palette(reduced, type.clip, time, MLOD_SAMPLE_LOOP, palette.data(),
                                                       joints);
        if (r != MLOD_OK) {
            error = std::string("skeleton layer: ") + mlod_result_string(r);
            ok = false;
            break;
        }
        if (panels.empty()) skinnedBounds(vertices, palette.data(), lo, hi);
        const std::vector<V3> at = jointPositions(palette.data(), inverse_bind, joints);
        rr.begin(w, h, 4, Rgba{236, 240, 244, 255});
        rr.setViewProjection(panelViewProjection(lo, hi, w, h));
        rr.uploadPalettes(palette.data(), joints);
        MeshStyle faded;
        faded.tint[0] = faded.tint[1] = faded.tint[2] = 0.92f, faded.tint[3] = 0.6f;
        rr.drawMesh(posed.mesh(0), posed.indexBuffer(0), posed.members()[0].index_count, M4{}, 0, faded);
        std::vector<FlatVertex> bones, kept_dots, removed_dots;
        std::vector<bool> is_kept(joints, false);
        for (uint32_t k = 0; k < kept_count; ++k) {
            is_kept[kept[k]] = true;
            const V3 p = at[kept[k]];
            kept_dots.push_back(FlatVertex{{p.x, p.y, p.z}, {0.85f, 0.15f, 0.1f, 1}});
            if (kept_parents[k] >= 0) {
                const V3 q = at[size_t(kept_parents[k])];
                bones.push_back(FlatVertex{{q.x, q.y, q.z}, {0.1f, 0.2f, 0.45f, 1}});
                bones.push_back(FlatVertex{{p.x, p.y, p.z}, {0.1f, 0.2f, 0.45f, 1}});
            }
        }
        for (uint32_t j = 0; j < joints; ++j)
            if (!is_kept[j]) removed_dots.push_back(FlatVertex{{at[j].x, at[j].y, at[j].z}, {0.55f, 0.55f, 0.55f, 1}});
        rr.drawFlat(bones, GL_LINES, 3.0f, true);
        rr.drawFlat(removed_dots, GL_POINTS, 5.0f, true);
        rr.drawFlat(kept_dots, GL_POINTS, 9.0f, true);
        panels.push_back(rr.finish());
        char caption[96];
        std::snprintf(caption, sizeof caption, "level %u (t %.2f)\n%u of %u joints", level, double(t), kept_count,
                      joints);
        captions.push_back(caption);
    }
    mlod_reduced_skeleton_destroy(reduced);
    mlod_skeleton_lod_destroy(lod);
    if (!ok) return false;
    return composeStrip(panels, captions, "skeleton levels of " + fileName(type.path) +
                                              ": kept joints (red), bones, removed joints (grey)")
        .writePng(job.out_dir + "/skeleton_strip.png", error);
}
