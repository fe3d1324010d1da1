#include "strip_common.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

void skinnedBounds(const VertexArrays& v, const float* palette, V3& lo, V3& hi) {
    lo = v3(1e30f, 1e30f, 1e30f), hi = v3(-1e30f, -1e30f, -1e30f);
    for (uint32_t i = 0; i < v.count; ++i) {
        float p[3] = {0, 0, 0}, total = 0;
        for (int k = 0; k < 4; ++k) {
            const float w = v.weights[4 * size_t(i) + k];
            if (w <= 0) continue;
            total += w;
            const float* m = palette + 16 * size_t(v.joints[4 * size_t(i) + k]);
            const float* x = &v.positions[3 * size_t(i)];
            for (int r = 0; r < 3; ++r) p[r] += w * (m[r] * x[0] + m[4 + r] * x[1] + m[8 + r] * x[2] + m[12 + r]);
        }
        if (total <= 0) continue;
        lo = v3(std::min(lo.x, p[0]), std::min(lo.y, p[1]), std::min(lo.z, p[2]));
        hi = v3(std::max(hi.x, p[0]), std::max(hi.y, p[1]), std::max(hi.z, p[2]));
    }
}

M4 panelViewProjection(V3 lo, V3 hi, int width, int height) {
    const V3 center = (lo + hi) * 0.5f, size = hi - lo;
    const float fov = 0.5f, aspect = float(width) / float(height);
    // Look along the thinner horizontal extent (a character's front or back, usually),
    // a little from the side and above.
    const bool along_x = size.x < size.z;
    const V3 dir = normalize(along_x ? v3(1.0f, 0.2f, 0.45f) : v3(-0.45f, 0.2f, 1.0f));
    const float across = along_x ? size.z : size.x, depth = along_x ? size.x : size.z;
    const float t = std::tan(fov * 0.5f);
    const float distance = 1.1f * std::max(0.5f * size.y / t, 0.5f * across / (t * aspect)) + 0.5f * depth;
    return perspective(fov, aspect, distance * 0.05f, distance * 4.0f) * lookAt(center + dir * distance, center, v3(0, 1, 0));
}

Image composeStrip(const std::vector<Image>& panels, const std::vector<std::string>& captions,
                   const std::string& title) {
    const int gap = 8, top = 34, caption_h = 84, scale = 2;
    int w = gap, h = 0;
    for (const Image& p : panels) w += p.width() + gap, h = std::max(h, p.height());
    Image out(w, top + h + caption_h, Rgba{255, 255, 255, 255});
    out.drawText(gap, 10, title, Rgba{20, 20, 20, 255}, scale);
    int x = gap;
    for (size_t i = 0; i < panels.size(); ++i) {
        out.paste(panels[i], x, top);
        std::istringstream lines(i < captions.size() ? captions[i] : "");
        std::string line;
        int y = top + h + 8;
        while (std::getline(lines, line)) {
            out.drawText(x + (panels[i].width() - Image::textWidth(line, scale)) / 2, y, line, Rgba{20, 20, 20, 255},
                         scale);
            y += 18;
        }
        x += panels[i].width() + gap;
    }
    return out;
}

bool poseOneCharacter(const CharacterType& type, Crowd& crowd, uint32_t frames, std::string& error) {
    CrowdOptions options;
    options.max_characters = 1;
    options.full_detail = true;
    options.jobs = 1;
    if (!crowd.create({type}, options, error)) return false;
    mlod_character_desc c;
    MLOD_INIT(&c);
    c.clip = type.clip;
    c.time = 0.3f;
    if (!crowd.spawn(0, c, error)) return false;
    for (uint32_t f = 0; f < frames; ++f) {
        mlod_frame_desc d;
        MLOD_INIT(&d);
        d.eye[2] = 3.0f;
        d.dt = 1.0f / 30.0f;
        if (!crowd.frame(d, error)) return false;
    }
    return true;
}

std::vector<V3> jointPositions(const float* palette, const std::vector<float>& inverse_bind, uint32_t joints) {
    std::vector<V3> out(joints);
    for (uint32_t j = 0; j < joints; ++j) {
        M4 p, ibm;
        std::copy(palette + 16 * size_t(j), palette + 16 * size_t(j) + 16, p.m);
        std::copy(inverse_bind.begin() + 16 * size_t(j), inverse_bind.begin() + 16 * size_t(j) + 16, ibm.m);
        const M4 model = p * inverse(ibm);
        out[j] = v3(model.m[12], model.m[13], model.m[14]);
    }
    return out;
}

bool readSkeleton(const mlod_asset* asset, std::vector<float>& inverse_bind, std::vector<int32_t>& parents,
                  std::string& error) {
    mlod_asset_info info;
    MLOD_INIT(&info);
    mlod_result r = mlod_asset_get_info(asset, &info);
    if (r == MLOD_OK) {
        inverse_bind.resize(16 * size_t(info.joint_count));
        parents.resize(info.joint_count);
        r = mlod_asset_get_inverse_bind_matrices(asset, inverse_bind.data(), info.joint_count);
    }
    if (r == MLOD_OK) r = mlod_asset_get_joint_parents(asset, parents.data(), info.joint_count);
    if (r != MLOD_OK) error = std::string("reading the skeleton: ") + mlod_result_string(r);
    return r == MLOD_OK;
}

std::string fileName(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }
