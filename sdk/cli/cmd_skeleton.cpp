// `mlod skeleton FILE [--clip NAME] [--threshold T] [--hold fit|mean|bind|curve] [--order measured|energy]
// [--json]`: the skeleton LoD at one threshold: every joint's label, energy, kept flag and new
// parent (a dropped joint: the kept joint that carries it), and every level's measured error.
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/io/import.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"

namespace mlod::cli {
namespace {

// Kept: its new parent (null for a root). Dropped: the kept ancestor carrying it (never null).
const char* parentName(const Asset& a, const ReducedSkeleton& r, uint32_t joint) {
    if (!r.isKept(joint)) return a.skeleton.names[r.remap[joint]].c_str();
    const int32_t p = r.parentOriginal(r.compact[joint]);
    return p == kNoParent ? nullptr : a.skeleton.names[p].c_str();
}

void printJson(const Asset& a, const SkeletonLod& lod, int32_t clip, const ReducedSkeleton& r) {
    const float* energy = lod.clipEnergies(clip);
    JsonWriter w(stdout);
    w.beginObject();
    w.key("kept"); w.value(r.kept_count);
    w.key("total"); w.value(a.skeleton.jointCount());
    // Measured errors (metres, skinned vertices against full detail): this level's, then every level's.
    const double unit = a.unit_metres;
    const LevelError e = lod.levelError(clip, r.level);
    w.key("level"); w.value(r.level);
    w.key("max_error_m"); w.value(unit * e.max_m);
    w.key("rms_error_m"); w.value(unit * e.rms_m);
    w.key("hold"); w.value(lod.options().hold == SkeletonHold::BindPose ? "bind"
                                : lod.options().hold == SkeletonHold::ClipMean ? "mean"
                                : lod.options().hold == SkeletonHold::Curve ? "curve" : "fit");
    w.key("order"); w.value(lod.options().order == SkeletonOrder::Energy ? "energy" : "measured");
    w.key("levels");
    w.beginArray();
    for (uint32_t l = 0; l < lod.levelCount(clip); ++l) {
        const LevelError le = lod.levelError(clip, l);
        w.beginObject();
        w.key("level"); w.value(l);
        w.key("kept"); w.value(a.skeleton.jointCount() - lod.dropOrder(clip).removedCount(l));
        w.key("threshold"); w.value(static_cast<double>(lod.dropOrder(clip).levelThreshold(l)));
        w.key("max_error_m"); w.value(unit * le.max_m);
        w.key("rms_error_m"); w.value(unit * le.rms_m);
        w.endObject();
    }
    w.endArray();
    w.key("joints");
    w.beginArray();
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
        w.beginObject();
        w.key("name"); w.value(a.skeleton.names[j].c_str());
        w.key("label"); w.value(jointLabelName(lod.graph().label(j)));
        w.key("energy"); w.value(static_cast<double>(energy[j]));
        w.key("kept"); w.value(r.isKept(j));
        w.key("parent"); w.value(parentName(a, r, j));  // null for roots only
        w.endObject();
    }
    w.endArray();
    w.endObject();
    w.finish();
}

void printText(const Asset& a, const SkeletonLod& lod, int32_t clip, float threshold, const ReducedSkeleton& r) {
    const float* energy = lod.clipEnergies(clip);
    std::printf("%-28s %-13s %12s  %-4s  %s\n", "joint", "label", "energy", "kept", "parent (dropped: carried by)");
    for (uint32_t j = 0; j < a.skeleton.jointCount(); ++j) {
        const char* parent = parentName(a, r, j);
        std::printf("%-28s %-13s %12.6f  %-4s  %s\n", a.skeleton.names[j].c_str(),
                    jointLabelName(lod.graph().label(j)), static_cast<double>(energy[j]), r.isKept(j) ? "yes" : "no",
                    parent ? parent : "(root)");
    }
    const LevelError e = lod.levelError(clip, r.level);
    std::printf("kept %u of %u joints at threshold %g, level %u of %u (%s): error max %.4g m, rms %.4g m\n",
                r.kept_count, a.skeleton.jointCount(), static_cast<double>(threshold), r.level, lod.levelCount(clip),
                clip == kAllClips ? "all clips" : a.clips[clip].name.c_str(), a.unit_metres * e.max_m,
                a.unit_metres * e.rms_m);
}

}  // namespace

int runSkeleton(const Args& args) {
    if (args.positional.size() != 1) return usageError(args, "expected one FILE");
    const Logger log = stderrLogger();
    float threshold = 0.5f;
    ImportOptions import_options;
    int hold = 0, order = 0;  // the defaults: fitted hold, measured order
    if (!optionFloat(args, "--threshold", 0.0f, 1.0f, threshold) || !importOptions(args, import_options) ||
        !optionChoice(args, "--hold", {"fit", "mean", "bind", "curve"}, hold) || !optionChoice(args, "--order", {"measured", "energy"}, order))
        return kExitUsage;
    SkeletonLodOptions options;
    const SkeletonHold holds[] = {SkeletonHold::Fitted, SkeletonHold::ClipMean, SkeletonHold::BindPose, SkeletonHold::Curve};
    options.hold = holds[hold];
    options.order = order == 1 ? SkeletonOrder::Energy : SkeletonOrder::MeasuredCost;
    Asset asset;
    if (!ok(loadAsset(args.positional[0].c_str(), import_options, log, asset))) return kExitInput;
    int32_t clip = kAllClips;
    if (const std::string* name = args.get("--clip"))
        if (!ok(SkeletonLod::findClip(asset, name->c_str(), log, clip))) return kExitInput;
    SkeletonLod lod;
    if (!ok(lod.build(asset, options, log))) return kExitInput;
    ReducedSkeleton reduced;
    reduced.resize(asset.skeleton.jointCount());
    if (!ok(lod.extract(clip, threshold, reduced, log))) return kExitInput;
    if (args.has("--json")) printJson(asset, lod, clip, reduced);
    else printText(asset, lod, clip, threshold, reduced);
    return kExitOk;
}

}  // namespace mlod::cli
