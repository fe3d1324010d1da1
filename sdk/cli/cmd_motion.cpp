// `mlod motion FILE [--clip NAME] [--cost pair|deviation|model] [--json]`: the motion tree
// of each clip and the compression-style error of a standard set of levels (100%, 75%,
// 50%, 25%, 10% of the keys and the two-key level). Errors are in the skeleton's units
// (unit_m: metres per unit). One clip (or --clip): one object; several: an array.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/io/import.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/motion/motion_level_error.hpp"

namespace mlod::cli {
namespace {

constexpr const char* kUsage = "usage: mlod motion FILE [--clip NAME] [--cost pair|deviation|model] [--unit U] [--json]\n";

struct ClipReport {
    const Clip* clip = nullptr;
    MotionTree tree;
    uint32_t levels[6] = {};
    uint32_t level_count = 0;
    MotionErrorProfile profile;
    std::vector<LevelError> skinned;  // per profiled level: LevelError (skinned vertices, or joints without a mesh)
};

bool parseCost(const std::string& s, MergeCost& out) {
    if (s == "pair") out = MergeCost::PairEnergy;
    else if (s == "deviation") out = MergeCost::Deviation;
    else if (s == "model") out = MergeCost::ModelSpace;
    else return false;
    return true;
}

const char* costName(MergeCost c) {
    return c == MergeCost::PairEnergy ? "pair" : c == MergeCost::Deviation ? "deviation" : "model";
}

Result analyse(const Asset& asset, const Clip& clip, const MotionTreeOptions& tree_options,
               const MotionErrorOptions& error_options, const Logger& log, ClipReport& out) {
    out.clip = &clip;
    Result r = buildMotionTree(asset.skeleton, clip, tree_options, log, out.tree);
    if (!ok(r)) return r;
    out.level_count = standardLevels(out.tree, out.levels);
    r = measureErrorProfile(asset.skeleton, clip, out.tree, out.levels, out.level_count, error_options, log,
                            out.profile);
    if (!ok(r)) return r;
    // The skinned error of the same levels against the full clip (what a screen-error controller reads).
    Array<MotionKeys> keys;
    keys.reserve(out.profile.levels.size() + 1);
    keys.emplace_back();
    r = buildLevelKeys(out.tree, clip, 0, log, keys.back());
    for (size_t i = 0; ok(r) && i < out.profile.levels.size(); ++i) {
        keys.emplace_back();
        r = buildLevelKeys(out.tree, clip, out.profile.levels[i], log, keys.back());
    }
    if (!ok(r)) return r;
    std::vector<LevelError> errors(keys.size());
    const uint32_t index = static_cast<uint32_t>(&clip - asset.clips.data());
    r = measureMotionKeyErrors(asset, index, keys.data(), static_cast<uint32_t>(keys.size()), RotationBlend::Slerp, log,
                               errors.data(), nullptr);
    out.skinned.assign(errors.begin() + 1, errors.end());
    return r;
}

void printJsonClip(JsonWriter& w, const Asset& asset, const ClipReport& c, MergeCost cost, float probe) {
    w.beginObject();
    w.key("clip"); w.value(c.clip->name.c_str());
    w.key("duration"); w.value(static_cast<double>(c.clip->duration));
    w.key("source_keys"); w.value(c.clip->key_count);
    w.key("joints"); w.value(asset.skeleton.jointCount());
    w.key("cost"); w.value(costName(cost));
    w.key("unit_m"); w.value(static_cast<double>(assetUnitMetres(asset)));
    w.key("virtual_vertex_distance"); w.value(static_cast<double>(probe));
    w.key("levels");
    w.beginArray();
    for (size_t i = 0; i < c.profile.levels.size(); ++i) {
        const MotionError& e = c.profile.errors[i];
        w.beginObject();
        w.key("level"); w.value(c.profile.levels[i]);
        w.key("keys"); w.value(c.tree.keyCountAt(c.profile.levels[i]));
        w.key("max_error"); w.value(static_cast<double>(e.max_error));
        w.key("mean_error"); w.value(static_cast<double>(e.mean_error));
        w.key("p99_error"); w.value(static_cast<double>(e.p99_error));
        w.key("max_error_m"); w.value(assetUnitMetres(asset) * static_cast<double>(c.skinned[i].max_m));
        w.key("rms_error_m"); w.value(assetUnitMetres(asset) * static_cast<double>(c.skinned[i].rms_m));
        w.endObject();
    }
    w.endArray();
    w.endObject();
}

void printTextClip(const Asset& asset, const ClipReport& c) {
    const double mm = assetUnitMetres(asset) * 1000.0;
    std::printf("clip '%s': %u keys, %.4f s, %u joints (errors in mm at %g m per unit)\n", c.clip->name.c_str(),
                c.clip->key_count, static_cast<double>(c.clip->duration), asset.skeleton.jointCount(),
                static_cast<double>(assetUnitMetres(asset)));
    std::printf("  %6s %6s %12s %12s %12s\n", "level", "keys", "max", "mean", "p99");
    for (size_t i = 0; i < c.profile.levels.size(); ++i) {
        const MotionError& e = c.profile.errors[i];
        std::printf("  %6u %6u %12.3f %12.3f %12.3f\n", c.profile.levels[i], c.tree.keyCountAt(c.profile.levels[i]),
                    e.max_error * mm, e.mean_error * mm, e.p99_error * mm);
    }
}

}  // namespace

int runMotion(const Args& args) {
    if (args.positional.size() != 1) {
        std::fputs(kUsage, stderr);
        return kExitUsage;
    }
    MotionTreeOptions tree_options;
    if (const std::string* cost = args.get("--cost")) {
        if (!parseCost(*cost, tree_options.cost)) {
            std::fprintf(stderr, "mlod: --cost must be pair, deviation or model, not '%s'\n%s", cost->c_str(), kUsage);
            return kExitUsage;
        }
    }
    ImportOptions import_options;
    if (!importOptions(args, import_options)) return kExitUsage;
    const char* path = args.positional[0].c_str();
    const Logger log = stderrLogger();
    Asset asset;
    if (!ok(loadAsset(path, import_options, log, asset))) return kExitInput;
    if (asset.clips.empty()) {
        std::fprintf(stderr, "mlod: error: %s: the file has no animation clips\n", path);
        return kExitInput;
    }
    int32_t only = -1;
    if (const std::string* name = args.get("--clip")) {
        only = asset.findClip(name->c_str());
        if (only < 0) {
            std::string names;
            for (const Clip& c : asset.clips) names += (names.empty() ? "'" : ", '") + std::string(c.name.c_str()) + "'";
            std::fprintf(stderr, "mlod: error: %s: no clip named '%s' (clips: %s)\n", path, name->c_str(), names.c_str());
            return kExitInput;
        }
    }
    MotionErrorOptions error_options;
    error_options.virtual_vertex_distance = kVirtualVertexMetres / assetUnitMetres(asset);
    // The tree's points: its own default (1/50 of the bind extent, motion_tree.hpp), the rule a
    // character type builds with, so `mlod motion` shows the tree the type uses.

    const size_t first = only < 0 ? 0 : static_cast<size_t>(only);
    const size_t last = only < 0 ? asset.clips.size() : first + 1;
    std::vector<ClipReport> reports(last - first);
    for (size_t i = first; i < last; ++i)
        if (!ok(analyse(asset, asset.clips[i], tree_options, error_options, log, reports[i - first]))) return kExitInput;

    if (args.has("--json")) {
        JsonWriter w(stdout);
        const bool array = reports.size() > 1;
        if (array) w.beginArray();
        for (const ClipReport& r : reports) printJsonClip(w, asset, r, tree_options.cost, error_options.virtual_vertex_distance);
        if (array) w.endArray();
        w.finish();
    } else {
        std::printf("file: %s (cost: %s, virtual vertices at 3 cm)\n", path, costName(tree_options.cost));
        for (const ClipReport& r : reports) printTextClip(asset, r);
    }
    return kExitOk;
}

}  // namespace mlod::cli
