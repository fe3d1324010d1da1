// `mlod info FILE [--json]`: what the file holds, as the file stores it.
#include <cstdio>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/io/import.hpp"

namespace mlod::cli {
namespace {

void printJson(const Asset& a) {
    JsonWriter w(stdout);
    w.beginObject();
    w.key("file"); w.value(a.source_path.c_str());
    w.key("joints"); w.value(a.skeleton.jointCount());
    w.key("vertices"); w.value(a.source.vertices);
    w.key("triangles"); w.value(a.source.triangles);
    w.key("max_influences"); w.value(a.mesh.max_influences);
    w.key("rigid_attachments"); w.value(a.source.rigid_attachments);
    w.key("unit_m"); w.value(static_cast<double>(a.unit_metres));
    w.key("clips");
    w.beginArray();
    for (const Clip& c : a.clips) {
        w.beginObject();
        w.key("name"); w.value(c.name.c_str());
        w.key("keys"); w.value(c.key_count);
        w.key("duration"); w.value(static_cast<double>(c.duration));
        w.key("sample_rate"); w.value(static_cast<double>(c.sample_rate));
        w.endObject();
    }
    w.endArray();
    w.endObject();
    w.finish();
}

void printText(const Asset& a) {
    std::printf("file:       %s\n", a.source_path.c_str());
    std::printf("joints:     %u\n", a.skeleton.jointCount());
    std::printf("vertices:   %u (as stored)\n", a.source.vertices);
    std::printf("triangles:  %u (as stored)\n", a.source.triangles);
    if (a.hasMesh())
        std::printf("influences: up to %u per vertex; %u rigid attachment(s)\n", a.mesh.max_influences,
                    a.source.rigid_attachments);
    std::printf("unit:       %g m\n", static_cast<double>(a.unit_metres));
    std::printf("clips:      %zu\n", a.clips.size());
    for (const Clip& c : a.clips)
        std::printf("  %-24s %5u keys  %8.4f s  %6.2f Hz\n", c.name.empty() ? "(unnamed)" : c.name.c_str(),
                    c.key_count, c.duration, c.sample_rate);
}

}  // namespace

int runInfo(const Args& args) {
    if (args.positional.size() != 1) return usageError(args, "expected one FILE");
    ImportOptions options;
    if (!importOptions(args, options)) return kExitUsage;
    Asset asset;
    const Result r = loadAsset(args.positional[0].c_str(), options, stderrLogger(), asset);
    if (!ok(r)) return kExitInput;
    if (args.has("--json")) printJson(asset);
    else printText(asset);
    return kExitOk;
}

}  // namespace mlod::cli
