// `mlod cook IN -o OUT.mlod [build options]`: builds IN's character type (every layer, as a
// crowd context uses it) and writes it as an LoD cache file (docs/cache_format.md), which
// `mlod info`, `mlod lod`, mlod_character_type_load and the sample hosts read in place of IN.
#include <chrono>
#include <cstdio>
#include <string>
#include <sys/stat.h>

#include "cli.hpp"
#include "mlod/offline/type_cache.hpp"

namespace mlod::cli {
namespace {

// The same file under two names (or one path twice).
bool sameFile(const char* a, const char* b) {
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0) return false;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

int runCook(const Args& args) {
    if (args.positional.size() != 1) return usageError(args, "expected one input FILE");
    const std::string* out = args.get("-o");
    if (!out || out->empty()) return usageError(args, "-o OUT.mlod is required");
    const char* in = args.positional[0].c_str();
    if (sameFile(in, out->c_str()) || args.positional[0] == *out) {
        std::fprintf(stderr, "mlod: error: %s: -o names the input file; cook refuses to overwrite it\n", in);
        return kExitUsage;
    }
    CharacterTypeOptions options;
    if (!parseTypeOptions(args, &options)) return kExitUsage;
    ImportOptions import_options;
    if (!importOptions(args, import_options)) return kExitUsage;
    const Logger log = stderrLogger();
    if (isCacheFile(in)) {
        std::fprintf(stderr, "mlod: error: %s: already an mlod cache file (cook reads glTF)\n", in);
        return kExitInput;
    }
    Asset asset;
    if (!ok(loadAsset(in, import_options, log, asset))) return kExitInput;
    CharacterType type;
    const auto start = std::chrono::steady_clock::now();
    if (!ok(type.build(asset, options, in, log))) return kExitInput;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!ok(saveTypeCache(type, out->c_str(), log))) return kExitInput;
    // A clip-less asset's type holds one bind-pose clip; say so rather than count it as the file's.
    const std::string clips = asset.clips.empty() ? std::string("0 clips (the bind pose stands in)")
                                                  : std::to_string(type.clipCount()) + " clips";
    std::printf("%s: %u joints, %s, %u vertices (%u with the collapses' new ones), levels %u/%u/%u "
                "(skeleton/mesh/motion), built in %.2f s -> %s (%zu bytes)\n",
                in, type.jointCount(), clips.c_str(), type.mesh().source_vertex_count, type.mesh().vertexCount(),
                type.levelCount(0), type.levelCount(1), type.levelCount(2), seconds, out->c_str(),
                typeCacheSize(type));
    return kExitOk;
}

}  // namespace mlod::cli
