#include <algorithm>
#include <cstdio>

#include "pictures.hpp"
#include "scene.hpp"

namespace {
Rgba toRgba(const float c[3]) { return Rgba{uint8_t(c[0] * 255), uint8_t(c[1] * 255), uint8_t(c[2] * 255), 255}; }
}  // namespace

bool writeCrowdPicture(const PictureJob& job, std::string& error) {
    Camera camera;
    camera.eye = v3(0, 1.7f, 0);
    camera.target = v3(0, 0.2f, 40);
    Crowd crowd;
    CrowdOptions options;
    options.max_characters = job.characters;
    options.incremental = job.incremental;
    options.pixel_tolerance = job.crowd_tolerance;
    CrowdLayout layout;
    layout.characters = job.characters;
    if (!crowd.create(job.types, options, error) || !spawnCrowd(crowd, job.types, layout, camera, error) ||
        !runFrames(crowd, camera, 30, 1.0f / 30.0f, error))
        return false;
    Renderer& r = *job.renderer;
    r.begin(camera.width, camera.height, 4, Rgba{168, 196, 222, 255});
    r.setViewProjection(camera.viewProjection());
    r.drawGround(400.0f, 2.0f, Rgba{120, 128, 112, 255});
    crowd.draw(r, true);
    Image img = r.finish();

    // Legend: characters per mesh level, with the level's triangles (first type).
    const mlod_character_type_info& info = crowd.typeInfo(0);
    const uint32_t levels = std::min<uint32_t>(info.level_count[MLOD_LAYER_MESH], 8);
    std::vector<uint32_t> per_level(levels, 0), tris(levels, 0);
    for (const CrowdMember& m : crowd.members()) {
        const uint32_t l = std::min(m.lod.level[MLOD_LAYER_MESH], levels - 1);
        ++per_level[l];
        if (m.type == 0) tris[l] = m.lod.triangles;
    }
    const int scale = 2, row = 22, box_w = 440;
    img.fillRect(12, 12, box_w, 34 + row * int(levels) + 48, Rgba{255, 255, 255, 255});
    char line[160];
    std::snprintf(line, sizeof line, "%zu characters, %u types, 1-200 m", crowd.members().size(), crowd.typeCount());
    img.drawText(22, 20, line, Rgba{20, 20, 20, 255}, scale);
    for (uint32_t l = 0; l < levels; ++l) {
        const int y = 46 + row * int(l);
        img.fillRect(22, y, 16, 16, toRgba(kLevelColors[l]));
        std::snprintf(line, sizeof line, "mesh level %u: %u chars", l, per_level[l]);
        img.drawText(46, y + 2, line, Rgba{20, 20, 20, 255}, scale);
    }
    const mlod_frame_stats s = crowd.stats();
    std::snprintf(line, sizeof line, "triangles %.0f%% of full detail",
                  s.full_triangles ? 100.0 * double(s.triangles) / double(s.full_triangles) : 0.0);
    img.drawText(22, 46 + row * int(levels) + 2, line, Rgba{20, 20, 20, 255}, scale);
    std::snprintf(line, sizeof line, "screen error <= %.1f px (max %.2f)", double(job.crowd_tolerance),
                  double(s.max_error_px));
    img.drawText(22, 46 + row * int(levels) + 24, line, Rgba{20, 20, 20, 255}, scale);
    return img.writePng(job.out_dir + "/crowd.png", error);
}
