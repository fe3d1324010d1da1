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
