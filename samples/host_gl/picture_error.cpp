#include <cstdio>

#include "pictures.hpp"
#include "scene.hpp"
#include "silhouette.hpp"
#include "strip_common.hpp"

namespace {
const Rgba kSky{168, 196, 222, 255};

Camera errorCamera(int width, int height) {
    Camera c;
    c.eye = v3(0, 1.7f, 0);
    c.target = v3(0, 0.2f, 40);
    c.width = width, c.height = height;
    return c;
}

// Shaded (no tint) and id renders of a crowd, without multisampling (exact coverage).
void renderBoth(Renderer& r, Crowd& crowd, const Camera& camera, Image& shaded, Image& ids) {
    r.begin(camera.width, camera.height, 0, kSky);
    r.setViewProjection(camera.viewProjection());
    r.drawGround(400.0f, 2.0f, Rgba{120, 128, 112, 255});
    crowd.draw(r, false);
    shaded = r.finish();
    r.begin(camera.width, camera.height, 0, Rgba{0, 0, 0, 255});
    r.setViewProjection(camera.viewProjection());
    crowd.drawIds(r);
    ids = r.finish();
}
}  // namespace

bool measureError(const PictureJob& job, int width, int height, ErrorMeasure& out, Image* picture,
                  std::string& error) {
    const Camera camera = errorCamera(width, height);
    CrowdLayout layout;
    layout.characters = job.characters;
    Crowd full, lod;
    CrowdOptions options;
    options.max_characters = job.characters;
    options.incremental = job.incremental;
    CrowdOptions full_options = options;
    full_options.full_detail = true;
    options.full_detail = !job.lod;
    // The same characters, the same frames: only the LoD differs.
    if (!full.create(job.types, full_options, error) || !lod.create(job.types, options, error) ||
        !spawnCrowd(full, job.types, layout, camera, error) || !spawnCrowd(lod, job.types, layout, camera, error) ||
        !runFrames(full, camera, 30, 1.0f / 30.0f, error) || !runFrames(lod, camera, 30, 1.0f / 30.0f, error))
        return false;
    Image full_shaded, full_ids, lod_shaded, lod_ids;
    renderBoth(*job.renderer, full, camera, full_shaded, full_ids);
    renderBoth(*job.renderer, lod, camera, lod_shaded, lod_ids);
    const SilhouetteDiff d = compareRenders(full_shaded, lod_shaded, full_ids, lod_ids);
    out.differing_share = d.differing_share;
    out.covered_share = d.covered_share;
    out.max_silhouette_shift = d.max_shift;
    out.width = full_shaded.width(), out.height = full_shaded.height();
    if (picture) {
        const mlod_frame_stats s = lod.stats();
        char line[200];
        std::snprintf(line, sizeof line, "LoD: %.0f%% of triangles, %.0f%% of joints\n%.2f%% of pixels differ\nlargest silhouette shift %.1f px",
                      s.full_triangles ? 100.0 * double(s.triangles) / double(s.full_triangles) : 0.0,
                      s.full_joints ? 100.0 * double(s.joints) / double(s.full_joints) : 0.0,
                      100 * d.differing_share, d.max_shift);
        char title[200];
        std::snprintf(title, sizeof title, "%zu characters, 1-200 m, %dx%d, 60 deg vertical fov: the same frame twice",
                      lod.members().size(), width, height);
        Image heat = differenceHeatMap(full_shaded, lod_shaded);
        for (int y = 0; y < heat.height(); ++y)  // the crowd in dark grey where nothing differs
            for (int x = 0; x < heat.width(); ++x) {
                const Rgba& id = full_ids.at(x, y);
                Rgba& p = heat.at(x, y);
                if ((id.r | id.g | id.b) && !(p.r | p.g | p.b)) p = Rgba{48, 48, 56, 255};
            }
        *picture = composeStrip({full_shaded, lod_shaded, heat},
                                {"full detail", "LoD", line}, title);
    }
    return true;
}

bool writeErrorPicture(const PictureJob& job, std::string& error) {
    ErrorMeasure m;
    Image picture;
    if (!measureError(job, 640, 360, m, &picture, error)) return false;
    std::printf("host_gl: error.png: %.2f%% of the pixels differ, largest silhouette shift %.1f px (640x360)\n",
                100 * m.differing_share, m.max_silhouette_shift);
    return picture.writePng(job.out_dir + "/error.png", error);
}
