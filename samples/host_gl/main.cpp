// mlod_host_gl: an OpenGL 3.3 core host over mlod.h. Per character type one vertex buffer
// (the build's) and the shared level index buffers; per frame every character's palette
// into one texture buffer; linear blend skinning in the vertex shader. Headless (EGL
// surfaceless, Mesa's llvmpipe) it writes the pictures of docs/integration.md with
// --out DIR, or runs the screen-error check with --check; --window opens a GLFW window
// with a free camera when built with GLFW.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <mlod/mlod.h>

#include "gl_headless.hpp"
#include "pictures.hpp"
#include "window.hpp"

namespace {

struct Options {
    std::string out_dir;
    std::vector<std::string> assets;
    uint32_t characters = 300;
    bool incremental = false;
    bool window = false;
    bool check = false;
    bool identical = false;  // --check with both crowds at full detail: must render the same
    float tolerance = 1.0f;  // the screen-error controller's bound; --check: the silhouette shift allowed
    float crowd_tolerance = 4.0f;  // crowd.png's bound
    int width = 320, height = 240;  // --check image size
};

int usage() {
    std::fprintf(stderr,
                 "usage: mlod_host_gl [--out DIR] [--check [--size WxH]] [--tolerance PX] [--crowd-tolerance PX] [--window]\n"
                 "                    [--characters N] [--incremental] [ASSET.glb ...]\n"
                 "  --out DIR        write crowd.png, lod_strip.png, skeleton_strip.png, motion_strip.png,\n"
                 "                   error.png (headless)\n"
                 "  --tolerance PX   the screen-error controller's bound (default 1 pixel; error.png, --check)\n"
                 "  --crowd-tolerance PX  crowd.png's bound (default 4 pixels, so that the levels show)\n"
                 "  --check          render a small crowd at full detail and with LoD, print the measures,\n"
                 "                   fail when the silhouette shift exceeds the tolerance\n"
                 "  --identical      with --check: both crowds at full detail (the renders must match)\n"
                 "  --window         a window with a free camera (needs a display and GLFW)\n"
                 "  ASSET            character types (default: the bundled CesiumMan, Wizard, RiggedFigure)\n");
    return 2;
}

bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        if (a == "--out" && has_value) o.out_dir = argv[++i];
        else if (a == "--characters" && has_value) {
            const long n = std::strtol(argv[++i], nullptr, 10);
            if (n < 1 || n > 100000) {
                std::fprintf(stderr, "mlod_host_gl: --characters takes 1..100000\n");
                return false;
            }
            o.characters = uint32_t(n);
        } else if (a == "--tolerance" && has_value) {
            o.tolerance = std::strtof(argv[++i], nullptr);
            if (!(o.tolerance > 0)) {
                std::fprintf(stderr, "mlod_host_gl: --tolerance takes pixels > 0\n");
                return false;
            }
        } else if (a == "--crowd-tolerance" && has_value) {
            o.crowd_tolerance = std::strtof(argv[++i], nullptr);
            if (!(o.crowd_tolerance > 0)) {
                std::fprintf(stderr, "mlod_host_gl: --crowd-tolerance takes pixels > 0\n");
                return false;
            }
        } else if (a == "--size" && has_value) {
            if (std::sscanf(argv[++i], "%dx%d", &o.width, &o.height) != 2 || o.width < 16 || o.height < 16 ||
                o.width > 8192 || o.height > 8192) {
                std::fprintf(stderr, "mlod_host_gl: --size takes WxH, 16..8192 each\n");
                return false;
            }
        } else if (a == "--incremental") o.incremental = true;
        else if (a == "--window") o.window = true;
        else if (a == "--check") o.check = true;
        else if (a == "--identical") o.identical = true;
        else if (!a.empty() && a[0] == '-') {
            std::fprintf(stderr, "mlod_host_gl: unknown option %s\n", a.c_str());
            return false;
        } else o.assets.push_back(a);
    }
    if (o.out_dir.empty() && !o.check && !o.window) return false;
    if (o.assets.empty())
        for (const char* a : {"cesium-man/CesiumMan.glb", "quaternius-wizard/Wizard.glb",
                              "rigged-figure/RiggedFigure.glb"})
            o.assets.push_back(std::string(MLOD_HOST_GL_ASSETS) + "/" + a);
    return true;
}

void MLOD_CALL logToStderr(mlod_log_level level, const char* message, void*) {
    if (level == MLOD_LOG_ERROR) std::fprintf(stderr, "mlod error: %s\n", message);
}

// A walking or running clip when the asset names one, else its first clip.
uint32_t pickClip(const mlod_asset* asset) {
    mlod_asset_info info;
    MLOD_INIT(&info);
    mlod_asset_get_info(asset, &info);
    for (const char* want : {"walk", "run"})
        for (uint32_t c = 0; c < info.clip_count; ++c) {
            mlod_clip_info ci;
            MLOD_INIT(&ci);
            if (mlod_asset_get_clip_info(asset, c, &ci) != MLOD_OK || !ci.name) continue;
            std::string name(ci.name);
            for (char& ch : name) ch = char(ch | 0x20);
            if (name.find(want) != std::string::npos) return c;
        }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parse(argc, argv, o)) return usage();

    std::vector<mlod_asset*> assets;
    PictureJob job;
    int status = 1;
    for (const std::string& path : o.assets) {
        mlod_asset_load_desc load;
        MLOD_INIT(&load);
        load.path = path.c_str();
        load.logger.log = logToStderr;
        mlod_asset* asset = nullptr;
        const mlod_result r = mlod_asset_load(&load, MLOD_HEADER_VERSION, &asset);
        if (r != MLOD_OK) {
            std::fprintf(stderr, "mlod_host_gl: %s: %s\n", path.c_str(), mlod_result_string(r));
            for (mlod_asset* a : assets) mlod_asset_destroy(a);
            return 1;
        }
        assets.push_back(asset);
        CharacterType t;
        t.path = path;
        t.asset = asset;
        t.clip = pickClip(asset);
        std::string warning;
        if (!loadMaterials(path, t.materials, warning)) std::fprintf(stderr, "mlod_host_gl: %s\n", warning.c_str());
        job.types.push_back(std::move(t));
    }
    job.characters = o.characters;
    job.incremental = o.incremental;
    job.lod = !o.identical;
    job.pixel_tolerance = o.tolerance;
    job.crowd_tolerance = o.crowd_tolerance;
    job.out_dir = o.out_dir;

    if (o.window) {
        status = runWindow(job);
    } else {
        std::string error;
        HeadlessGl context;
        Renderer renderer;
        job.renderer = &renderer;
        if (!context.create(error)) {
            std::fprintf(stderr, "mlod_host_gl: no headless OpenGL: %s\n", error.c_str());
            status = 3;  // scripts/demo falls back to the C host on this code
        } else if (!renderer.init(error) || !buildTypes(job.types, error)) {
            std::fprintf(stderr, "mlod_host_gl: %s\n", error.c_str());
        } else if (o.check) {
            ErrorMeasure m;
            if (!measureError(job, o.width, o.height, m, nullptr, error)) {
                std::fprintf(stderr, "mlod_host_gl: %s\n", error.c_str());
            } else {
                std::printf("check%s: %dx%d, %u characters; covered %.1f%% of the pixels; differing %.2f%%; "
                            "largest silhouette shift %.1f px (tolerance %.1f px; mlod's largest projected "
                            "error %.2f px)\n",
                            o.identical ? " (full detail twice)" : "", m.width, m.height, o.characters,
                            100 * m.covered_share, 100 * m.differing_share, m.max_silhouette_shift,
                            double(o.tolerance), m.predicted_max_error);
                const bool ok = m.width == o.width && m.height == o.height && m.covered_share > 0.01 &&
                                m.max_silhouette_shift <= o.tolerance &&
                                (!o.identical || (m.max_silhouette_shift == 0 && m.differing_share == 0));
                std::printf("%s\n", ok ? "check passed" : "check FAILED");
                status = ok ? 0 : 1;
            }
        } else {
            mkdir(o.out_dir.c_str(), 0755);
            std::printf("host_gl: %s\n", context.renderer());
            struct Step {
                const char* file;
                bool (*write)(const PictureJob&, std::string&);
            };
            const Step steps[] = {{"crowd.png", writeCrowdPicture},
                                  {"lod_strip.png", writeLodStripPicture},
                                  {"error.png", writeErrorPicture},
                                  {"skeleton_strip.png", writeSkeletonStripPicture},
                                  {"motion_strip.png", writeMotionStripPicture}};
            status = 0;
            for (const Step& s : steps) {
                if (!s.write(job, error)) {
                    std::fprintf(stderr, "mlod_host_gl: %s: %s\n", s.file, error.c_str());
                    status = 1;
                    break;
                }
                std::printf("host_gl: wrote %s/%s\n", o.out_dir.c_str(), s.file);
            }
        }
    }
    job.types.clear();
    for (mlod_asset* a : assets) mlod_asset_destroy(a);
    return status;
}
