// `mlod info FILE [--json]`: what the file holds, as the file stores it. An LoD cache file
// (told by its magic) reports the character type it holds: the same fields where the type
// knows them, plus its format version, source and levels per layer.
#include <cstdio>

#include "cli.hpp"
#include "json_writer.hpp"
#include "mlod/io/import.hpp"
#include "mlod/offline/type_cache.hpp"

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
    w.key("materials");
    w.beginArray();
    for (const String& name : a.material_names) {
        w.beginObject();
        w.key("name"); w.value(name.c_str());
        w.endObject();
    }
    w.endArray();
    w.key("textures"); w.value(a.source.textures);
    w.key("images"); w.value(a.source.images);
    w.key("samplers"); w.value(a.source.samplers);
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
    std::printf("materials:  %zu (%u textures, %u images, %u samplers)\n", a.material_names.size(), a.source.textures,
                a.source.images, a.source.samplers);
    for (const String& name : a.material_names) std::printf("  %s\n", name.empty() ? "(unnamed)" : name.c_str());
    std::printf("clips:      %zu\n", a.clips.size());
    for (const Clip& c : a.clips)
        std::printf("  %-24s %5u keys  %8.4f s  %6.2f Hz\n", c.name.empty() ? "(unnamed)" : c.name.c_str(),
                    c.key_count, c.duration, c.sample_rate);
}

void printTypeJson(const char* path, const CharacterType& t) {
    JsonWriter w(stdout);
    w.beginObject();
    w.key("file"); w.value(path);
    w.key("kind"); w.value("mlod cache file");
    w.key("format_version"); w.value(kTypeCacheFormatVersion);
    w.key("source"); w.value(t.source());
    w.key("joints"); w.value(t.jointCount());
    w.key("vertices"); w.value(t.mesh().source_vertex_count);
    w.key("triangles"); w.value(t.mesh().source_triangle_count);
    w.key("max_influences"); w.value(t.mesh().vertices.max_influences);
    w.key("unit_m"); w.value(static_cast<double>(t.unitMetres()));
    w.key("levels");
    w.beginArray();
    for (uint32_t l = 0; l < 3; ++l) w.value(t.levelCount(l));  // skeleton, mesh, motion
    w.endArray();
    w.key("clips");
    w.beginArray();
    for (uint32_t c = 0; c < t.clipCount(); ++c) {
        const ClipInfo& clip = t.clip(c);
        w.beginObject();
        w.key("name"); w.value(clip.name.c_str());
        w.key("keys"); w.value(clip.key_count);
        w.key("duration"); w.value(static_cast<double>(clip.duration));
        w.key("sample_rate"); w.value(static_cast<double>(clip.sample_rate));
        w.endObject();
    }
    w.endArray();
    w.endObject();
    w.finish();
}

void printTypeText(const char* path, const CharacterType& t) {
    std::printf("file:       %s (mlod cache file, format version %u, cooked from %s)\n", path, kTypeCacheFormatVersion,
                t.source());
    std::printf("joints:     %u\n", t.jointCount());
    std::printf("vertices:   %u (source), %u with the collapses' new vertices\n", t.mesh().source_vertex_count,
                t.mesh().vertexCount());
    std::printf("triangles:  %u (source)\n", t.mesh().source_triangle_count);
    std::printf("influences: up to %u per vertex\n", t.mesh().vertices.max_influences);
    std::printf("unit:       %g m\n", static_cast<double>(t.unitMetres()));
    std::printf("levels:     %u skeleton, %u mesh, %u motion\n", t.levelCount(0), t.levelCount(1), t.levelCount(2));
    std::printf("clips:      %u\n", t.clipCount());
    for (uint32_t c = 0; c < t.clipCount(); ++c) {
        const ClipInfo& clip = t.clip(c);
        std::printf("  %-24s %5u keys  %8.4f s  %6.2f Hz\n", clip.name.empty() ? "(unnamed)" : clip.name.c_str(),
                    clip.key_count, static_cast<double>(clip.duration), static_cast<double>(clip.sample_rate));
    }
}

}  // namespace

int runInfo(const Args& args) {
    if (args.positional.size() != 1) return usageError(args, "expected one FILE");
    ImportOptions options;
    if (!importOptions(args, options)) return kExitUsage;
    if (isCacheFile(args.positional[0].c_str())) {
        CharacterType type;
        if (!ok(loadTypeCacheFile(args.positional[0].c_str(), InputLimits{}, stderrLogger(), type))) return kExitInput;
        if (args.has("--json")) printTypeJson(args.positional[0].c_str(), type);
        else printTypeText(args.positional[0].c_str(), type);
        return kExitOk;
    }
    Asset asset;
    const Result r = loadAsset(args.positional[0].c_str(), options, stderrLogger(), asset);
    if (!ok(r)) return kExitInput;
    if (args.has("--json")) printJson(asset);
    else printText(asset);
    return kExitOk;
}

}  // namespace mlod::cli
