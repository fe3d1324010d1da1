// `mlod`: the SDK's command-line tool. Exit codes: 0 ok, 1 usage, 2 bad input.
#include <cstdio>
#include <cstring>

#include "cli.hpp"

namespace {

struct Command {
    const char* name;
    const char* usage;
    std::vector<std::string> valued_options;
    int (*run)(const mlod::cli::Args&);
};

const Command kCommands[] = {
    {"info", "info FILE [--json]            joints, mesh and clips as the file stores them", {}, mlod::cli::runInfo},
    {"skeleton", "skeleton FILE [--clip NAME] [--threshold T] [--json]  skeleton LoD: labels, energies, kept joints",
     {"--clip", "--threshold"}, mlod::cli::runSkeleton},
    {"eval", "eval ORIGINAL CANDIDATE [--clip NAME] [--mesh N] [--frames N] [--samples N] [--json]  pose-space error", {"--clip", "--mesh", "--frames", "--samples"}, mlod::cli::runEval},
    {"bake", "bake IN -o OUT.glb --ratio R [--ratio R ...] [--cost compactness|quadric] [--eligibility literal|blend|all] [--tau X]  full mesh + one simplified level per ratio (MSFT_lod)",
     {"-o", "--ratio", "--cost", "--eligibility", "--tau"}, mlod::cli::runBake},
    {"motion", "motion FILE [--clip NAME] [--cost pair|deviation|model] [--json]  motion LoD: keys and error per level",
     {"--clip", "--cost"}, mlod::cli::runMotion},
};

void usage() {
    std::fprintf(stderr, "usage: mlod COMMAND ...\ncommands:\n");
    for (const Command& c : kCommands) std::fprintf(stderr, "  mlod %s\n", c.usage);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        usage();
        return argc < 2 ? mlod::cli::kExitUsage : mlod::cli::kExitOk;
    }
    for (const Command& c : kCommands) {
        if (std::strcmp(argv[1], c.name) != 0) continue;
        mlod::cli::Args args;
        if (!mlod::cli::parseArgs(argc, argv, 2, c.valued_options, args)) return mlod::cli::kExitUsage;
        return c.run(args);
    }
    std::fprintf(stderr, "mlod: unknown command '%s'\n", argv[1]);
    usage();
    return mlod::cli::kExitUsage;
}
