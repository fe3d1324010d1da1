// Shared pieces of the `mlod` commands: argument reading and a stderr logger.
#pragma once
#include <string>
#include <vector>

#include "mlod/core/log.hpp"

namespace mlod::cli {

constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;  // bad command line
constexpr int kExitInput = 2;  // the input could not be used (message on stderr)

// Errors and warnings to stderr, prefixed "mlod: ".
Logger stderrLogger();

struct Args {
    std::vector<std::string> positional;
    std::vector<std::pair<std::string, std::string>> options;  // --name value (value "" for flags)
    bool has(const char* name) const;
    const std::string* get(const char* name) const;  // last occurrence
    std::vector<std::string> all(const char* name) const;
};

// Parses argv[first..]; `valued` lists the options that take a value.
bool parseArgs(int argc, char** argv, int first, const std::vector<std::string>& valued, Args& out);

int runInfo(const Args& args);
int runSkeleton(const Args& args);
int runEval(const Args& args);
int runBake(const Args& args);
int runMotion(const Args& args);

}  // namespace mlod::cli
