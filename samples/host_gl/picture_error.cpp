#include <algorithm>
#include <cmath>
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
// Supersampling of the silhouette renders: a silhouette shift is measured in 1/4 pixels, so
// rasterizing a sub-pixel part (a staff, a finger) at one pixel's resolution does not count
// as a shift of a whole pixel. Parts thinner than a sample are also drawn as lines
// (Crowd::drawOne), so they are measured by where they are, not by which samples they hit.
// A character larger than kSilhouetteTarget / 4 pixels is rendered at less (down to below
// one sample per pixel for one larger than the target).
constexpr float kSilhouetteSupersampling = 4.0f;
constexpr int kSilhouetteTarget = 2048;  // square target each silhouette is drawn into

// The largest silhouette shift over the characters, in pixels: each character alone in both
// crowds (nothing in front of it), inside a box around its bounding sphere. The box is drawn
// whole, also where it leaves the screen: the projection is re-aimed at the box, so a part the
// screen's edge would cut off still counts where it really is (a shape cut by the edge moves
// its cut along the edge far more than the shape moves, which is not a shift of the character).
double largestSilhouetteShift(Renderer& r, const Crowd& full, const Crowd& lod, const Camera& camera) {
    const M4 view_projection = camera.viewProjection();
    const float w = float(camera.width), h = float(camera.height);
    const float focal = view_projection.m[5] * 0.5f * h;  // screen pixels per unit at depth 1
    r.begin(kSilhouetteTarget, kSilhouetteTarget, 0, Rgba{0, 0, 0, 255});
    double worst = 0;
    for (size_t i = 0; i < full.members().size(); ++i) {
        const CrowdMember& m = full.members()[i];
        const GpuMesh& mesh = full.mesh(m.type);
        const V3 lo = v3(mesh.boundsMin()[0], mesh.boundsMin()[1], mesh.boundsMin()[2]);
        const V3 hi = v3(mesh.boundsMax()[0], mesh.boundsMax()[1], mesh.boundsMax()[2]);
        // A sphere around any pose: the bind box's half diagonal r0, centred r0 above the
        // feet, radius 1.5 r0 (the bind shape may lie along another axis than the pose).
        const float r0 = 0.5f * length(hi - lo);
        const V3 center = v3(m.model.m[12], m.model.m[13] + r0, m.model.m[14]);
        float clip[4];
        transformClip(view_projection, center, clip);
        if (clip[3] < -1.5f * r0) continue;  // behind the camera
        // The box in screen pixels (rows from the top), unclipped; a character the near plane
        // may cut (within its sphere of the eye) gets the screen.
        float x0 = 0, y0 = 0, x1 = w, y1 = h;
        if (clip[3] > 1.5f * r0) {
            const float px = (clip[0] / clip[3] * 0.5f + 0.5f) * w, py = (0.5f - clip[1] / clip[3] * 0.5f) * h;
            const float pr = 1.5f * r0 * focal / clip[3] + 2.0f;
            x0 = px - pr, y0 = py - pr, x1 = px + pr, y1 = py + pr;
            if (x1 < 0 || y1 < 0 || x0 > w || y0 > h) continue;  // wholly off screen
        }
        const float scale = std::min(kSilhouetteSupersampling, float(kSilhouetteTarget) / std::max(x1 - x0, y1 - y0));
        const int tw = std::max(1, std::min(kSilhouetteTarget, int(std::ceil((x1 - x0) * scale))));
        const int th = std::max(1, std::min(kSilhouetteTarget, int(std::ceil((y1 - y0) * scale))));
        // Clip space re-aimed: screen pixel (sx, sy) lands on target pixel ((sx - x0) scale, (sy - y0) scale).
        const float t = float(kSilhouetteTarget);
        M4 aim;
        aim.m[0] = w * scale / t;
        aim.m[12] = (0.5f * w - x0) * scale * 2.0f / t - 1.0f;
        aim.m[5] = h * scale / t;
        aim.m[13] = 1.0f - (0.5f * h - y0) * scale * 2.0f / t;
        r.setViewProjection(aim * view_projection);
        Image a, b;
        r.beginRegion(0, 0, tw, th, Rgba{0, 0, 0, 255});
        full.uploadPalettes(r);
        full.drawOne(r, i);
        a = r.readRegion(0, 0, tw, th);
        r.beginRegion(0, 0, tw, th, Rgba{0, 0, 0, 255});
        lod.uploadPalettes(r);
        lod.drawOne(r, i);
        b = r.readRegion(0, 0, tw, th);
        worst = std::max(worst, silhouetteShift(a, b) / double(scale));
    }
    return worst;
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
    options.pixel_tolerance = job.pixel_tolerance;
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
    const SilhouetteDiff d = compareRenders(full_shaded, lod_shaded, full_ids);
    out.differing_share = d.differing_share;
    out.covered_share = d.covered_share;
    out.max_silhouette_shift = largestSilhouetteShift(*job.renderer, full, lod, camera);
    out.width = full_shaded.width(), out.height = full_shaded.height();
    out.predicted_max_error = lod.stats().max_error_px;
    if (picture) {
        const mlod_frame_stats s = lod.stats();
        char line[200];
        std::snprintf(line, sizeof line, "LoD: %.0f%% of triangles, %.0f%% of joints\n%.2f%% of pixels differ\nlargest silhouette shift %.1f px\ntolerance %.1f px, mlod's bound %.2f px",
                      s.full_triangles ? 100.0 * double(s.triangles) / double(s.full_triangles) : 0.0,
                      s.full_joints ? 100.0 * double(s.joints) / double(s.full_joints) : 0.0,
                      100 * d.differing_share, out.max_silhouette_shift, double(job.pixel_tolerance), double(s.max_error_px));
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
    std::printf("host_gl: error.png: %.2f%% of the pixels differ, largest silhouette shift %.1f px (640x360; "
                "screen-error tolerance %.1f px, mlod's largest projected error %.2f px)\n",
                100 * m.differing_share, m.max_silhouette_shift, double(job.pixel_tolerance), m.predicted_max_error);
    return picture.writePng(job.out_dir + "/error.png", error);
}
