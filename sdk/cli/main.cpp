// `mlod`: the SDK's command-line tool. Exit codes: 0 ok, 1 usage, 2 bad input.
#include <cstdio>
#include <cstring>
#include <new>

#include "cli.hpp"

namespace {

using mlod::cli::CommandSpec;
using mlod::cli::kUnitOption;
using mlod::cli::OptionKind;

constexpr OptionKind kFlag = OptionKind::Flag, kValue = OptionKind::Value, kRepeated = OptionKind::Repeated;

const CommandSpec kCommands[] = {
    {"info", "info FILE [--unit U] [--json]            joints, mesh and clips as the file stores them (glTF, BVH or an .mlod cache file)",
     {{"--json", kFlag}, kUnitOption}, mlod::cli::runInfo},
    {"skeleton", "skeleton FILE [--clip NAME] [--threshold T] [--hold fit|mean|bind|curve] [--order measured|energy] [--unit U] [--json]  skeleton LoD: labels, energies, kept joints, level errors",
     {{"--clip", kValue}, {"--threshold", kValue}, {"--hold", kValue}, {"--order", kValue}, {"--json", kFlag}, kUnitOption},
     mlod::cli::runSkeleton},
    {"eval", "eval ORIGINAL CANDIDATE [--clip NAME] [--mesh N] [--frames N] [--samples N] [--unit U] [--json]  pose-space error",
     {{"--clip", kValue}, {"--mesh", kValue}, {"--frames", kValue}, {"--samples", kValue}, {"--json", kFlag}, kUnitOption},
     mlod::cli::runEval},
    {"bake", "bake IN -o OUT.glb|.gltf|.vrm --ratio R [--ratio R ...] [--step edge|triangle] [--cost compactness|quadric] [--eligibility literal|blend|all] [--tau X] [--tolerance PX] [--width PX] [--height PX]  the input file again, its mesh replaced by the full mesh + one simplified level per ratio (MSFT_lod); materials, textures, nodes, animations and extensions kept; never overwrites IN",
     {{"-o", kValue}, {"--ratio", kRepeated}, {"--step", kValue}, {"--cost", kValue}, {"--eligibility", kValue}, {"--tau", kValue},
      {"--tolerance", kValue}, {"--width", kValue}, {"--height", kValue}},
     mlod::cli::runBake},
    {"cook", "cook IN -o OUT.mlod [--step edge|triangle] [--cost compactness|quadric] [--eligibility literal|blend|all] [--tau X] [--skeleton-levels N] [--mesh-levels N] [--motion-levels N] [--unit U]  build the character type once and write it as an LoD cache file",
     {{"-o", kValue}, {"--step", kValue}, {"--cost", kValue}, {"--eligibility", kValue}, {"--tau", kValue},
      {"--skeleton-levels", kValue}, {"--mesh-levels", kValue}, {"--motion-levels", kValue}, kUnitOption},
     mlod::cli::runCook},
    {"motion", "motion FILE [--clip NAME] [--cost pair|deviation|model] [--unit U] [--json]  motion LoD: keys and error per level",
     {{"--clip", kValue}, {"--cost", kValue}, {"--json", kFlag}, kUnitOption}, mlod::cli::runMotion},
    {"lod", "lod FILE [--clip NAME] [--json] [--fov DEG] [--height PX] [--tolerance PX] [--radius R] [--unit U]  every layer's levels, their errors, the distance each is used from",
     {{"--clip", kValue}, {"--fov", kValue}, {"--height", kValue}, {"--tolerance", kValue}, {"--radius", kValue},
      {"--json", kFlag}, kUnitOption},
     mlod::cli::runLod},
};

void usage(std::FILE* to) {
    std::fprintf(to, "usage: mlod COMMAND ...   (mlod COMMAND --help for one command)\ncommands:\n");
    for (const CommandSpec& c : kCommands) std::fprintf(to, "  mlod %s\n", c.usage);
    std::fprintf(to, "--unit U: metres per BVH length unit (m, cm, mm, in, ft, cmu or a number; default cmu = 0.056444)\n"
                     "exit codes: 0 ok, 1 usage, 2 bad input\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        usage(stderr);
        return mlod::cli::kExitUsage;
    }
    if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage(stdout);
        return mlod::cli::kExitOk;
    }
    for (const CommandSpec& c : kCommands) {
        if (std::strcmp(argv[1], c.name) != 0) continue;
        mlod::cli::Args args;
        const int parsed = mlod::cli::parseArgs(argc, argv, 2, c, args);
        if (parsed >= 0) return parsed;
        // The SDK lets an allocation failure through to its callers (the C layer and this
        // program): an out-of-memory run ends with a message, not an abort.
        try {
            return c.run(args);
        } catch (const std::bad_alloc&) {
            std::fprintf(stderr, "mlod %s: out of memory\n", c.name);
        } catch (...) {
            std::fprintf(stderr, "mlod %s: internal error (unexpected exception)\n", c.name);
        }
        return mlod::cli::kExitInput;
    }
    std::fprintf(stderr, "mlod: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return mlod::cli::kExitUsage;
}
