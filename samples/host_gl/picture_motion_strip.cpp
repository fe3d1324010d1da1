#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pictures.hpp"
#include "strip_common.hpp"

namespace {
// Local TRS (t xyz, r xyzw, s xyz) to a column-major matrix: scale, rotate, translate.
M4 trsMatrix(const float* trs) {
    const float x = trs[3], y = trs[4], z = trs[5], w = trs[6];
    M4 m;
    const float r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                        2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                        2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row) m.m[c * 4 + row] = r[c * 3 + row] * trs[7 + c];
    m.m[12] = trs[0], m.m[13] = trs[1], m.m[14] = trs[2];
    return m;
}

// Model-space position of every joint from local TRS (parents precede children).
void forwardKinematics(const std::vector<float>& trs, const std::vector<int32_t>& parents, std::vector<M4>& model) {
    for (size_t j = 0; j < parents.size(); ++j) {
        const M4 local = trsMatrix(&trs[10 * j]);
        model[j] = parents[j] >= 0 ? model[size_t(parents[j])] * local : local;
    }
}
}  // namespace

// One joint's model-space trajectory over the clip at several motion levels (the motion
// layer's materialized levels), over the full-detail one in grey, with the worst distance
// between them.
bool writeMotionStripPicture(const PictureJob& job, std::string& error) {
    const CharacterType& type = job.types[0];
    Crowd posed;
    if (!poseOneCharacter(type, posed, 1, error)) return false;
    const uint32_t joints = type.info.joint_count;
    std::vector<float> inverse_bind;
    std::vector<int32_t> parents;
    if (!readSkeleton(type.asset, inverse_bind, parents, error)) return false;
    mlod_clip_info clip;
    MLOD_INIT(&clip);
    mlod_asset_get_clip_info(type.asset, type.clip, &clip);

    mlod_motion_lod_desc desc;
    MLOD_INIT(&desc);
    desc.clip_index = type.clip;
    mlod_motion_lod* lod = nullptr;
    mlod_result r = mlod_motion_lod_create(type.asset, &desc, MLOD_HEADER_VERSION, &lod);
    uint32_t level_count = 0;
    if (r == MLOD_OK) r = mlod_motion_lod_get_level_count(lod, &level_count);
    if (r != MLOD_OK) {
        error = std::string("motion layer: ") + mlod_result_string(r);
        mlod_motion_lod_destroy(lod);
        return false;
    }
    // Each level's trajectory of every joint, sampled densely over one loop.
    const uint32_t samples = 160;
    std::vector<std::vector<V3>> path(level_count, std::vector<V3>(size_t(samples) * joints));
    std::vector<float> trs(10 * size_t(joints));
    std::vector<M4> model(joints);
    for (uint32_t l = 0; l < level_count && r == MLOD_OK; ++l) {
        uint32_t cursor = 0;
        for (uint32_t s = 0; s < samples && r == MLOD_OK; ++s) {
            const float t = clip.duration * float(s) / float(samples - 1);
            r = mlod_motion_lod_sample(lod, l, t, MLOD_SAMPLE_CLAMP, &cursor, trs.data(), joints);
            forwardKinematics(trs, parents, model);
            for (uint32_t j = 0; j < joints; ++j)
                path[l][size_t(s) * joints + j] = v3(model[j].m[12], model[j].m[13], model[j].m[14]);
        }
    }
    // The joint that travels farthest at full detail (a hand or a foot, usually).
    uint32_t joint = 0;
    float longest = -1;
    for (uint32_t j = 0; j < joints; ++j) {
        float d = 0;
        for (uint32_t s = 1; s < samples; ++s) d += length(path[0][size_t(s) * joints + j] - path[0][size_t(s - 1) * joints + j]);
        if (d > longest) longest = d, joint = j;
    }
    const char* joint_name = "";
    mlod_asset_get_joint_name(type.asset, joint, &joint_name);

    VertexArrays vertices;
    if (r != MLOD_OK || !readVertices(type.built.get(), vertices, error)) {
        if (r != MLOD_OK) error = std::string("mlod_motion_lod_sample: ") + mlod_result_string(r);
        mlod_motion_lod_destroy(lod);
        return false;
    }
    V3 lo, hi;
    skinnedBounds(vertices, posed.palette(0), lo, hi);
    Renderer& rr = *job.renderer;
    const int w = 320, h = 460;
    std::vector<Image> panels;
    std::vector<std::string> captions;
    const size_t shown = std::min<uint32_t>(level_count, 5);
    for (size_t i = 0; i < shown; ++i) {
        const uint32_t l = uint32_t(shown > 1 ? i * (level_count - 1) / (shown - 1) : 0);
        mlod_motion_level_info info;
        MLOD_INIT(&info);
        mlod_motion_lod_get_level_info(lod, l, &info);
        rr.begin(w, h, 4, Rgba{236, 240, 244, 255});
        rr.setViewProjection(panelViewProjection(lo, hi, w, h));
        rr.uploadPalettes(posed.palette(0), joints);
        MeshStyle faded;
        faded.tint[0] = faded.tint[1] = faded.tint[2] = 0.95f, faded.tint[3] = 0.7f;
        rr.drawMesh(posed.mesh(0), posed.indexBuffer(0), posed.members()[0].index_count, M4{}, 0, faded);
        std::vector<FlatVertex> full, level, marks;
        float worst = 0;
        for (uint32_t s = 0; s < samples; ++s) {
            const V3 a = path[0][size_t(s) * joints + joint], b = path[l][size_t(s) * joints + joint];
            full.push_back(FlatVertex{{a.x, a.y, a.z}, {0.45f, 0.45f, 0.45f, 1}});
            level.push_back(FlatVertex{{b.x, b.y, b.z}, {0.85f, 0.2f, 0.1f, 1}});
            worst = std::max(worst, length(a - b));
            if (s % 16 == 0) marks.push_back(level.back());  // so a joint the level holds still shows
        }
        rr.drawFlat(full, GL_LINE_STRIP, 5.0f, true);
        rr.drawFlat(level, GL_LINE_STRIP, 2.5f, true);
        rr.drawFlat(marks, GL_POINTS, 6.0f, true);
        panels.push_back(rr.finish());
        char caption[96];
        std::snprintf(caption, sizeof caption, "level %u: %u keys\nworst %.1f cm", l, info.key_count,
                      double(worst) * 100.0);
        captions.push_back(caption);
    }
    mlod_motion_lod_destroy(lod);
    return composeStrip(panels, captions, "motion levels of " + fileName(type.path) + ": trajectory of joint " +
                                              joint_name + " (grey: full clip)")
        .writePng(job.out_dir + "/motion_strip.png", error);
}
