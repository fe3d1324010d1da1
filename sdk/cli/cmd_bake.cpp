// `mlod bake IN -o OUT.glb --ratio R [--ratio R ...] [--step edge|triangle] [--cost compactness|quadric]
// [--eligibility literal|blend|all] [--tau X] [--tolerance PX] [--width PX] [--height PX]`: simplifies the asset's mesh with the
// mesh layer's collapse records and writes the input glTF (.glb, .gltf or .vrm) again with
// the full mesh plus one coarser level per ratio, chained with MSFT_lod, in place of the mesh;
// its nodes, materials, textures, images, samplers, animations and extensions are kept
// (docs/export.md). Never overwrites its input.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mlod/io/export.hpp"
#include "mlod/io/import.hpp"
#include "mlod/mesh/mesh_level_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/runtime/screen_error.hpp"

namespace mlod::cli {
namespace {

// Parses a ratio in (0, 1]; false (with a message) on anything else, NaN included.
bool parseRatio(const std::string& text, float* out) {
    char* end = nullptr;
    const float r = std::strtof(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(r > 0.0f && r <= 1.0f)) {
        std::fprintf(stderr, "mlod bake: --ratio '%s' is not a number in (0, 1]\n", text.c_str());
        return false;
    }
    *out = r;
    return true;
}

// True when both name one existing file (symlinks, relative paths and hard links included).
bool sameFile(const std::string& a, const std::string& b) {
    std::error_code ec;
    const bool same = std::filesystem::equivalent(a, b, ec);
    return !ec && same;
}

// The bounding sphere the coverage hints assume: half the bind-pose box diagonal.
float boundingRadius(const SkinnedMesh& mesh) {
    Vec3 lo = mesh.positions[0], hi = mesh.positions[0];
    for (const Vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return 0.5f * glm::length(hi - lo);
}

// MSFT_screencoverage from the levels' measured errors: level i hands over to level i + 1
// where level i + 1's error projects to the pixel tolerance (CoverageCamera's assumptions,
// docs/export.md); strictly decreasing, the coarsest never culled.
void setCoverageFromErrors(float radius, const CoverageCamera& camera, LodExportData& data) {
    for (size_t i = 0; i < data.levels.size(); ++i) {
        float hint = 0.0f;
        if (i + 1 < data.levels.size()) {
            hint = screenCoverageForError(data.levels[i + 1].max_error_m, radius, camera);
            if (i > 0) hint = std::min(hint, std::nextafter(data.levels[i - 1].screen_coverage, 0.0f));
        }
        data.levels[i].screen_coverage = hint;
    }
}

}  // namespace

int runBake(const Args& args) {
    if (args.positional.size() != 1) {
        std::fprintf(stderr, "mlod bake: expected one input file (mlod bake IN -o OUT.glb --ratio R ...)\n");
        return kExitUsage;
    }
    const std::string* out_path = args.get("-o");
    if (!out_path || out_path->empty()) {
        std::fprintf(stderr, "mlod bake: -o OUT.glb (or OUT.gltf) is required\n");
        return kExitUsage;
    }
    const std::string ext = out_path->substr(out_path->find_last_of('.') == std::string::npos ? out_path->size()
                                                                                               : out_path->find_last_of('.'));
    std::string lower_ext = ext;
    for (char& ch : lower_ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower_ext != ".glb" && lower_ext != ".gltf" && lower_ext != ".vrm") {
        std::fprintf(stderr, "mlod bake: -o %s: the output must end in .glb, .vrm or .gltf\n", out_path->c_str());
        return kExitUsage;
    }
    const std::vector<std::string> ratio_args = args.all("--ratio");
    if (ratio_args.empty()) {
        std::fprintf(stderr, "mlod bake: at least one --ratio R in (0, 1] is required\n");
        return kExitUsage;
    }
    std::vector<float> ratios;
    for (const std::string& text : ratio_args) {
        float r = 0.0f;
        if (!parseRatio(text, &r)) return kExitUsage;
        ratios.push_back(r);
    }
    MeshLodOptions mesh_options;
    if (!parseMeshOptions(args, &mesh_options)) return kExitUsage;
    // The camera the MSFT_screencoverage hints assume (docs/export.md).
    CoverageCamera camera;
    camera.pixel_tolerance = kDefaultPixelTolerance;
    if (!parsePositive(args, "--tolerance", camera.pixel_tolerance) ||
        !parsePositive(args, "--width", camera.viewport_width) || !parsePositive(args, "--height", camera.viewport_height))
        return kExitUsage;
    // Level 0 is always the full mesh (MSFT_lod's top node); the ratios add coarser levels.
    ratios.push_back(1.0f);
    std::sort(ratios.begin(), ratios.end(), [](float a, float b) { return a > b; });
    ratios.erase(std::unique(ratios.begin(), ratios.end()), ratios.end());

    const Logger log = stderrLogger();
    const char* in_path = args.positional[0].c_str();
    // The writer also refuses a .bin or image of the input (exportLodGltf with keep_source).
    if (sameFile(in_path, *out_path)) {
        std::fprintf(stderr, "mlod bake: -o %s is the input file %s: refusing to overwrite the input\n",
                     out_path->c_str(), in_path);
        return kExitInput;
    }
    Asset asset;
    if (!ok(loadAsset(in_path, ImportOptions{}, log, asset))) return kExitInput;
    if (!asset.hasMesh()) {
        std::fprintf(stderr, "mlod bake: %s: has no skinned mesh to simplify\n", in_path);
        return kExitInput;
    }
    // The build stops at the smallest level asked for: records past it would never be written,
    // and a small mesh may go below the library's default floor when the user asks for it.
    const uint32_t source_triangles = asset.mesh.triangleCount();
    mesh_options.min_triangles =
        std::max(1u, static_cast<uint32_t>(std::lround(static_cast<double>(ratios.back()) * source_triangles)));
    MeshLod lod(asset.resource);
    if (!ok(buildMeshLod(asset, mesh_options, in_path, log, lod))) return kExitInput;

    LodExportData data(asset.resource);
    const uint32_t truncated = fillExportVertices(lod.vertices, data);
    if (truncated > 0)
        logf(log, LogLevel::Warning, "%s: %u vertices had more than 4 influences: kept the 4 largest", in_path,
             truncated);
    uint32_t previous_level = 0;
    for (size_t i = 0; i < ratios.size(); ++i) {
        uint32_t level = 0;
        if (!ok(lod.levelForTriangleRatio(ratios[i], &level))) return kExitInput;
        const float achieved = static_cast<float>(lod.triangleCountAtLevel(level)) /
                               static_cast<float>(lod.source_triangle_count);
        if (i > 0 && level == previous_level) {
            logf(log, LogLevel::Warning, "%s: ratio %g reaches no coarser mesh than ratio %g (%.3f): level dropped",
                 in_path, static_cast<double>(ratios[i]), static_cast<double>(ratios[i - 1]),
                 static_cast<double>(achieved));
            continue;
        }
        if (achieved > ratios[i] + 0.01f)
            logf(log, LogLevel::Warning, "%s: ratio %g is below what the mesh allows: the level keeps %.3f", in_path,
                 static_cast<double>(ratios[i]), static_cast<double>(achieved));
        LodExportLevel out(asset.resource);
        extractLevelIndices(lod, level, out.indices, out.materials);
        out.ratio = achieved;
        out.max_error_m = measureMeshLevelError(lod, level).max_m;
        // A coarser level never claims less error than a finer one (as the controller reads them).
        if (!data.levels.empty()) out.max_error_m = std::max(out.max_error_m, data.levels.back().max_error_m);
        data.levels.push_back(std::move(out));
        previous_level = level;
    }
    setCoverageFromErrors(boundingRadius(asset.mesh), camera, data);

    ExportOptions export_options;
    export_options.keep_source = in_path;
    if (!ok(exportLodGltf(out_path->c_str(), asset, data, export_options, log))) return kExitInput;
    std::printf("%s: %zu levels (", out_path->c_str(), data.levels.size());
    for (size_t i = 0; i < data.levels.size(); ++i)
        std::printf("%s%zu triangles", i ? ", " : "", data.levels[i].indices.size() / 3);
    std::printf("), %u joints, %zu clips\n", asset.skeleton.jointCount(), asset.clips.size());
    return kExitOk;
}

}  // namespace mlod::cli
