// `mlod eval ORIGINAL CANDIDATE [--clip NAME] [--mesh N] [--frames N] [--samples N] [--json]`:
// pose-space error (ALGORITHMS.md 6) of a candidate file against the original. The
// candidate's joints are matched to the original's by name (by skin joint order where the
// names do not identify every joint: mapJoints) and follow the original's clip, so files from
// other tools (gltfpack: reordered or pruned nodes) compare directly.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/fidelity/joint_name_map.hpp"
#include "mlod/fidelity/pose_space_error.hpp"
#include "mlod/io/import.hpp"

namespace mlod::cli {
namespace {

constexpr const char* kEvalUsage =
    "usage: mlod eval ORIGINAL CANDIDATE [--clip NAME] [--mesh N] [--frames N] [--samples N] [--unit U] [--json]\n";

// A whole-string decimal in [min, max]; false (with a message) otherwise.
bool readCount(const Args& args, const char* option, long min, long max, long& out) {
    const std::string* text = args.get(option);
    if (!text) return true;
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || errno != 0 || v < min || v > max) {
        std::fprintf(stderr, "mlod: %s must be an integer in [%ld, %ld], not '%s'\n", option, min, max, text->c_str());
        return false;
    }
    out = v;
    return true;
}

void printJson(const PoseSpaceError& e) {
    JsonWriter w(stdout);
    w.beginObject();
    w.key("frames"); w.value(e.frames);
    w.key("original_triangles"); w.value(e.original_triangles);
    w.key("candidate_triangles"); w.value(e.candidate_triangles);
    w.key("diag"); w.value(e.diag);
    w.key("rms"); w.value(e.rms);
    w.key("max"); w.value(e.max);
    w.key("rms_rel"); w.value(e.rms_rel);
    w.key("max_rel"); w.value(e.max_rel);
    w.endObject();
    w.finish();
}

void printText(const PoseSpaceError& e, const char* clip_name, const JointNameMap& map, uint32_t samples) {
    std::printf("clip:       %s (%u frames, %u samples per surface per frame)\n", clip_name, e.frames, samples);
    std::printf("triangles:  original %u, candidate %u (%.1f%%)\n", e.original_triangles, e.candidate_triangles,
                e.original_triangles ? 100.0 * e.candidate_triangles / e.original_triangles : 0.0);
    if (map.matched_by_order)
        std::printf("joints:     %u matched by skin joint order (the names do not identify every joint)\n",
                    map.matched_by_order);
    else
        std::printf("joints:     %u matched by name, %u following an ancestor\n", map.matched_by_name,
                    map.matched_to_ancestor);
    std::printf("diag:       %.6g (bind-shape bounding box of the original)\n", e.diag);
    if (std::fabs(e.rest_diag - e.diag) > 0.01 * e.diag)
        std::printf("            note: skinned at rest the original spans %.6g (its inverse binds scale it);\n"
                    "            relative to that: rms %.4f%%, max %.4f%%\n",
                    e.rest_diag, 100.0 * e.rms / e.rest_diag, 100.0 * e.max / e.rest_diag);
    std::printf("rms:        %.6g  (%.4f%% of diag)\n", e.rms, 100.0 * e.rms_rel);
    std::printf("max:        %.6g  (%.4f%% of diag; worst frame %u at %.4f s)\n", e.max, 100.0 * e.max_rel,
                e.worst_frame, e.worst_frame_time);
}

}  // namespace

int runEval(const Args& args) {
    if (args.positional.size() != 2) {
        std::fputs(kEvalUsage, stderr);
        return kExitUsage;
    }
    long mesh_index = -1, frames = 24, samples = 4096;
    if (!readCount(args, "--mesh", 0, 1 << 30, mesh_index) || !readCount(args, "--frames", 0, 1 << 20, frames) ||
        !readCount(args, "--samples", 1, 1 << 24, samples)) {
        std::fputs(kEvalUsage, stderr);
        return kExitUsage;
    }
    ImportOptions original_options;
    if (!importOptions(args, original_options)) return kExitUsage;
    const Logger log = stderrLogger();
    const std::string& original_path = args.positional[0];
    const std::string& candidate_path = args.positional[1];

    Asset original, candidate;
    if (!ok(loadAsset(original_path.c_str(), original_options, log, original))) return kExitInput;
    ImportOptions candidate_options = original_options;
    candidate_options.only_mesh = static_cast<int32_t>(mesh_index);
    if (!ok(loadAsset(candidate_path.c_str(), candidate_options, log, candidate))) return kExitInput;
    if (!original.hasMesh()) {
        std::fprintf(stderr, "mlod: %s: no skinned mesh to compare\n", original_path.c_str());
        return kExitInput;
    }
    if (!candidate.hasMesh()) {
        std::fprintf(stderr, "mlod: %s: no skinned mesh to compare%s\n", candidate_path.c_str(),
                     mesh_index >= 0 ? " (check --mesh)" : "");
        return kExitInput;
    }

    const Clip* clip = nullptr;
    if (const std::string* name = args.get("--clip")) {
        const int32_t index = original.findClip(name->c_str());
        if (index < 0) {
            std::fprintf(stderr, "mlod: %s: no clip named '%s' (mlod info lists them)\n", original_path.c_str(),
                         name->c_str());
            return kExitInput;
        }
        clip = &original.clips[static_cast<size_t>(index)];
    } else if (!original.clips.empty()) {
        clip = &original.clips[0];
    }

    JointNameMap map;
    // Per joint: does the file name it (glTF; empty for BVH, whose joints always have names).
    const auto named = [](const Asset& a) {
        return a.source_joint_named.size() == a.skeleton.jointCount() ? a.source_joint_named.data() : nullptr;
    };
    if (!ok(mapJoints(original.skeleton, named(original), candidate.skeleton, named(candidate), log, map))) {
        std::fprintf(stderr, "mlod: %s: its skeleton does not match %s's\n", candidate_path.c_str(),
                     original_path.c_str());
        return kExitInput;
    }
    Character a, b;
    a.skeleton = &original.skeleton;
    a.mesh = &original.mesh;
    b.skeleton = &candidate.skeleton;
    b.mesh = &candidate.mesh;
    b.palette = paletteFromJointNameMap(map);

    PoseSpaceOptions options;
    options.max_frames = static_cast<uint32_t>(frames);
    options.sampling.samples = static_cast<uint32_t>(samples);
    PoseSpaceError e;
    if (!ok(poseSpaceError(a, b, clip, options, log, e))) return kExitInput;
    if (args.has("--json")) printJson(e);
    else printText(e, clip ? (clip->name.empty() ? "(unnamed)" : clip->name.c_str()) : "(none: bind pose)", map,
                   options.sampling.samples);
    return kExitOk;
}

}  // namespace mlod::cli
