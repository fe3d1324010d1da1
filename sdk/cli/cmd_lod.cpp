// `mlod lod FILE [--clip NAME] [--json] [--fov DEG] [--height PX] [--tolerance PX] [--radius R]`:
// every layer's levels with their measured errors (LevelError: skinned displacement against
// full detail, model-space units) and, for the given camera and pixel tolerance, the first
// distance at which the screen-error controller (default split, no hysteresis) picks each
// level for a character of bounding radius R (default: the character's own reach,
// skinned_reach.hpp). A file with a mesh and clips is built exactly as a crowd context builds
// it (CharacterType, default options); a file without a mesh gets
// its skeleton and motion levels measured on its joints, one without clips its mesh levels.
// An LoD cache file (mlod cook; told by its magic) reports the type it holds, as built.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/offline/character_type.hpp"
#include "mlod/offline/default_levels.hpp"
#include "mlod/offline/mesh_surface_error.hpp"
#include "mlod/offline/skinned_reach.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/io/import.hpp"
#include "mlod/motion/motion_level_error.hpp"
#include "mlod/runtime/screen_error.hpp"

namespace mlod::cli {
namespace {

constexpr const char* kUsage =
    "usage: mlod lod FILE [--clip NAME] [--json] [--fov DEG] [--height PX] [--tolerance PX] [--radius R] [--unit U]\n";
const char* kLayerNames[kLodLayerCount] = {"skeleton", "mesh", "motion"};
const char* kCostNames[kLodLayerCount] = {"joints", "triangles", "keys"};

struct Level {
    uint32_t cost = 0;  // kept joints, triangles or keys
    LevelError error;
    float max_error = 0.0f;  // non-decreasing: what the controller reads
    double from = -1.0;      // first distance it is picked from (-1: never)
};

struct ClipLevels {
    std::string name;
    std::vector<Level> layers[kLodLayerCount];  // an empty layer: not available for this file
    float vertex_speed = 0.0f;
    bool baked = false;  // the clip's baked level (docs/lod_control.md "Baked palettes"): error and bytes
    LevelError baked_error;
    uint64_t baked_bytes = 0;
    uint32_t baked_samples = 0;
};

void finish(std::vector<Level>& levels) {
    float running = 0.0f;
    for (size_t l = 0; l < levels.size(); ++l) {
        if (l > 0) running = std::max(running, levels[l].error.max_m);
        levels[l].max_error = running;
    }
}

// The first distance on a 1% geometric grid from 1/100 to 100000 radii at which each level is
// picked (relative to the character's size: a centimetre rig's grid is 100x a metre rig's).
void distances(ClipLevels& c, const LodCamera& camera, float tolerance, float radius) {
    ScreenErrorSettings settings;
    settings.pixel_tolerance = tolerance;
    std::vector<float> errors[kLodLayerCount];
    ScreenErrorLayers layers;
    uint32_t mask = 0;
    static const float kZero = 0.0f;
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        for (const Level& v : c.layers[l]) errors[l].push_back(v.max_error);
        layers.errors[l] = errors[l].empty() ? &kZero : errors[l].data();
        layers.count[l] = errors[l].empty() ? 1u : static_cast<uint32_t>(errors[l].size());
        if (!errors[l].empty()) mask |= 1u << l;
    }
    for (double d = 0.01 * radius; d <= 1.0e5 * radius; d *= 1.01) {
        const float allowed = unitsForPixels(tolerance, errorDistance(static_cast<float>(d), radius, 0.0f), camera);
        const ScreenErrorChoice choice = chooseScreenErrorLevels(settings, layers, allowed, mask, LodState{});
        for (uint32_t l = 0; l < kLodLayerCount; ++l)
            if (!c.layers[l].empty() && c.layers[l][choice.level[l]].from < 0.0) c.layers[l][choice.level[l]].from = d;
    }
}

void typeLevels(const CharacterType& type, std::vector<ClipLevels>& out) {
    out.resize(type.clipCount());
    for (uint32_t c = 0; c < type.clipCount(); ++c) {
        ClipLevels& cl = out[c];
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            cl.layers[l].resize(type.levelCount(l));
            for (uint32_t v = 0; v < type.levelCount(l); ++v) {
                Level& lv = cl.layers[l][v];
                lv.error = type.levelError(l, c, v);
                lv.max_error = type.levelMaxErrors(l, c)[v];
                lv.cost = l == 0   ? type.reducedSkeleton(c, v).kept_count
                          : l == 1 ? type.sharedLevels().levelTriangleCount(v)
                                   : type.motionKeys(c, v).keyCount();
            }
        }
        cl.vertex_speed = type.vertexSpeed(c);
        cl.baked = type.baked(c);
        cl.baked_error = type.bakedClip(c).error;
        cl.baked_bytes = type.bakedBytes(c);
        cl.baked_samples = type.bakedClip(c).sample_count;
    }
}

Result fromCharacterType(const Asset& asset, const char* path, const Logger& log, std::vector<ClipLevels>& out,
                         float& reach) {
    CharacterType type;
    Result r = type.build(asset, CharacterTypeOptions{}, path, log);
    if (!ok(r)) return r;
    typeLevels(type, out);
    reach = type.boundingRadius();
    return Result::Ok;
}

// Without a mesh (a BVH skeleton): the skeleton and motion layers, measured on the joints.
Result jointsOnly(const Asset& asset, const Logger& log, std::vector<ClipLevels>& out) {
    const CharacterTypeOptions defaults;
    SkeletonLod skeleton;
    Result r = skeleton.build(asset, log);
    if (!ok(r)) return r;
    for (uint32_t c = 0; c < asset.clips.size(); ++c) {
        ClipLevels& cl = out[c];
        const uint32_t joints = asset.skeleton.jointCount();
        std::vector<uint32_t> levels(std::max(defaults.skeleton_levels, skeletonLevelCap(joints)));
        const uint32_t n = skeletonTypeLevels(skeleton, static_cast<int32_t>(c), defaults.skeleton_levels, joints,
                                              levels.data());
        ReducedSkeleton reduced;
        reduced.resize(joints);
        for (uint32_t l = 0; l < n; ++l) {  // the levels a character type extracts
            skeleton.extractLevel(static_cast<int32_t>(c), levels[l], reduced);
            cl.layers[0].push_back(Level{reduced.kept_count, skeleton.levelError(static_cast<int32_t>(c), reduced.level)});
        }
        MotionLodOptions motion_options;
        motion_options.tree = defaults.motion_tree;
        motion_options.materialized_levels = motionTypeLevels(asset.clips[c].key_count, defaults.motion_levels);
        ClipMotionLod motion;
        r = buildClipMotionLod(asset.skeleton, asset.clips[c], motion_options, log, motion);
        MotionLevelErrors motion_errors;
        if (ok(r)) r = measureMotionLevelErrors(asset, c, motion, RotationBlend::Slerp, log, motion_errors);
        if (!ok(r)) return r;
        for (size_t l = 0; l < motion.levels.size(); ++l)
            cl.layers[2].push_back(Level{motion.levels[l].keyCount(), motion_errors.levels[l]});
        cl.vertex_speed = motion_errors.vertex_speed;
    }
    return Result::Ok;
}

// Without clips: the mesh layer's shared levels (errors over the bind pose the build samples).
Result meshOnly(const Asset& asset, const char* path, const Logger& log, ClipLevels& out, float& reach) {
    const CharacterTypeOptions defaults;
    MeshLod mesh;
    Result r = buildMeshLod(asset, defaults.mesh, path, log, mesh);
    SharedMeshLevels shared;
    if (ok(r)) r = buildTypeMeshLevels(mesh, defaults.mesh_levels, log, shared);
    Array<LevelError> errors;  // the type's measure: surface distance
    if (ok(r)) r = measureMeshSurfaceErrors(mesh, shared, log, errors);
    if (!ok(r)) return r;
    for (uint32_t l = 0; l < shared.levelCount(); ++l)
        out.layers[1].push_back(Level{shared.levelTriangleCount(l), errors[l]});
    reach = skinnedReach(mesh);
    return Result::Ok;
}

// Errors and distances are in the asset's units, `unit` metres each.
void printJson(const char* path, double unit, const std::vector<ClipLevels>& clips, float fov_deg, float height,
               float tolerance, float radius) {
    JsonWriter w(stdout);
    w.beginObject();
    w.key("file"); w.value(path);
    w.key("unit_m"); w.value(unit);
    w.key("fov_deg"); w.value(static_cast<double>(fov_deg));
    w.key("height_px"); w.value(static_cast<double>(height));
    w.key("tolerance_px"); w.value(static_cast<double>(tolerance));
    w.key("radius"); w.value(static_cast<double>(radius));
    w.key("clips");
    w.beginArray();
    for (const ClipLevels& c : clips) {
        w.beginObject();
        w.key("clip"); w.value(c.name);
        w.key("vertex_speed_m_per_s"); w.value(unit * c.vertex_speed);
        w.key("baked");
        if (!c.baked) {
            w.null();
        } else {
            w.beginObject();
            w.key("samples"); w.value(c.baked_samples);
            w.key("bytes"); w.value(static_cast<int64_t>(c.baked_bytes));
            w.key("max_error_m"); w.value(unit * c.baked_error.max_m);
            w.key("rms_error_m"); w.value(unit * c.baked_error.rms_m);
            w.endObject();
        }
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            w.key(kLayerNames[l]);
            w.beginArray();
            for (size_t v = 0; v < c.layers[l].size(); ++v) {
                const Level& lv = c.layers[l][v];
                w.beginObject();
                w.key("level"); w.value(static_cast<uint32_t>(v));
                w.key(kCostNames[l]); w.value(lv.cost);
                w.key("max_error_m"); w.value(unit * lv.error.max_m);
                w.key("rms_error_m"); w.value(unit * lv.error.rms_m);
                w.key("from_m");
                if (lv.from < 0.0) w.null();
                else w.value(unit * lv.from);
                w.endObject();
            }
            w.endArray();
        }
        w.endObject();
    }
    w.endArray();
    w.endObject();
    w.finish();
}

void printText(const char* path, double unit, const std::vector<ClipLevels>& clips, float fov_deg, float height,
               float tolerance, float radius) {
    std::printf("file: %s (errors in mm; 'from': first distance in m at which the controller picks the level, %g deg "
                "vertical fov, %g px high, %g px tolerance, bounding radius %g units)\n",
                path, static_cast<double>(fov_deg), static_cast<double>(height), static_cast<double>(tolerance),
                static_cast<double>(radius));
    for (const ClipLevels& c : clips) {
        std::printf("clip '%s' (vertex speed %.3f m/s)\n", c.name.c_str(), unit * c.vertex_speed);
        if (c.baked)
            std::printf("  baked    %u samples, %llu bytes, max %.3f rms %.3f (the full skeleton's palette, lerped)\n",
                        c.baked_samples, static_cast<unsigned long long>(c.baked_bytes),
                        unit * c.baked_error.max_m * 1000.0, unit * c.baked_error.rms_m * 1000.0);
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            if (c.layers[l].empty()) continue;
            std::printf("  %-8s %5s %9s %10s %10s %10s\n", kLayerNames[l], "level", kCostNames[l], "max", "rms", "from");
            for (size_t v = 0; v < c.layers[l].size(); ++v) {
                const Level& lv = c.layers[l][v];
                char from[32] = "never";
                if (lv.from >= 0.0) std::snprintf(from, sizeof from, "%.2f", unit * lv.from);
                std::printf("  %-8s %5zu %9u %10.3f %10.3f %10s\n", "", v, lv.cost,
                            unit * lv.error.max_m * 1000.0, unit * lv.error.rms_m * 1000.0,
                            from);
            }
        }
    }
}

}  // namespace

int runLod(const Args& args) {
    if (args.positional.size() != 1) {
        std::fputs(kUsage, stderr);
        return kExitUsage;
    }
    // --radius defaults to the character's own reach (skinned_reach.hpp), in its units.
    float fov_deg = 60.0f, height = 1080.0f, tolerance = kDefaultPixelTolerance, radius = 0.0f;
    if (!parsePositive(args, "--fov", fov_deg) || !parsePositive(args, "--height", height) ||
        !parsePositive(args, "--tolerance", tolerance) || !parsePositive(args, "--radius", radius))
        return kExitUsage;
    if (!(fov_deg < 180.0f)) {
        std::fprintf(stderr, "mlod: error: --fov %g must be below 180 degrees\n", static_cast<double>(fov_deg));
        return kExitUsage;
    }
    ImportOptions import_options;
    if (!importOptions(args, import_options)) return kExitUsage;
    const char* path = args.positional[0].c_str();
    const Logger log = stderrLogger();
    std::vector<ClipLevels> clips;
    double unit = 1.0;
    float reach = 1.0f;
    if (isCacheFile(path)) {
        CharacterType type;
        if (!ok(loadTypeCacheFile(path, InputLimits{}, log, type))) return kExitInput;
        typeLevels(type, clips);
        reach = type.boundingRadius();
        for (uint32_t c = 0; c < type.clipCount(); ++c) clips[c].name = type.clip(c).name.c_str();
        unit = type.unitMetres();
    } else {
        Asset asset;
        if (!ok(loadAsset(path, import_options, log, asset))) return kExitInput;
        if (asset.clips.empty() && !asset.hasMesh()) {
            std::fprintf(stderr, "mlod: error: %s: the file has neither a mesh nor a clip: no level to report\n", path);
            return kExitInput;
        }
        clips.resize(asset.clips.empty() ? 1 : asset.clips.size());
        Result r = asset.clips.empty() ? meshOnly(asset, path, log, clips[0], reach)
                   : asset.hasMesh()   ? fromCharacterType(asset, path, log, clips, reach)
                                       : jointsOnly(asset, log, clips);
        if (!ok(r)) return kExitInput;
        if (!asset.hasMesh()) reach = jointReach(asset);
        for (size_t c = 0; c < asset.clips.size(); ++c) clips[c].name = asset.clips[c].name.c_str();
        unit = assetUnitMetres(asset);
    }
    if (const std::string* name = args.get("--clip")) {
        size_t only = 0;
        while (only < clips.size() && clips[only].name != *name) ++only;
        if (only == clips.size()) {
            std::fprintf(stderr, "mlod: error: %s: no clip named '%s'\n", path, name->c_str());
            return kExitInput;
        }
        clips = {clips[only]};
    }
    if (!args.has("--radius")) radius = reach;
    LodCamera camera;
    camera.vertical_fov = fov_deg * 3.14159265f / 180.0f;
    camera.viewport_height = height;
    for (ClipLevels& c : clips) {
        for (auto& layer : c.layers) finish(layer);
        distances(c, camera, tolerance, radius);
    }
    if (args.has("--json")) printJson(path, unit, clips, fov_deg, height, tolerance, radius);
    else printText(path, unit, clips, fov_deg, height, tolerance, radius);
    return kExitOk;
}

}  // namespace mlod::cli
