// Shared pieces of the `mlod` commands: one command-line parser (every command declares its
// options; unknown, repeated or incomplete ones are refused), option value readers, the
// import options every loading command shares (--unit), and a stderr logger.
//
// Adding a command: write `int runX(const Args&)`, and add one CommandSpec line to main.cpp
// listing its options (give loading commands kUnitOption and read it with importOptions).
#pragma once
#include <string>
#include <vector>

#include "mlod/core/log.hpp"
#include "mlod/io/import.hpp"
#include "mlod/offline/character_type.hpp"

namespace mlod::cli {

// docs/getting_started.md: 1 is any command-line problem (an unknown or repeated option, a
// missing or malformed value, a value out of its range), 2 an input that cannot be used.
constexpr int kExitOk = 0;
constexpr int kExitUsage = 1;  // bad command line (message on stderr)
constexpr int kExitInput = 2;  // the input could not be used (message on stderr)

// Errors and warnings to stderr, prefixed "mlod: ".
Logger stderrLogger();

enum class OptionKind {
    Flag,      // --json
    Value,     // --clip NAME, at most once
    Repeated,  // --ratio R, any number of times
};

struct OptionSpec {
    const char* name;
    OptionKind kind;
};

// --unit U: metres per BVH unit (m, cm, mm, in, ft, cmu, or a number); glTF is in metres.
constexpr OptionSpec kUnitOption{"--unit", OptionKind::Value};

struct Args;

struct CommandSpec {
    const char* name;
    const char* usage;  // after "mlod ": arguments and a short description
    std::vector<OptionSpec> options;  // --help/-h is always accepted
    int (*run)(const Args&);
};

struct Args {
    const CommandSpec* command = nullptr;
    std::vector<std::string> positional;
    std::vector<std::pair<std::string, std::string>> options;  // --name value (value "" for flags)
    bool has(const char* name) const;
    const std::string* get(const char* name) const;  // the value of a Value option, or null
    std::vector<std::string> all(const char* name) const;
};

// Parses argv[first..] against `spec`. Returns -1 when the command should run, otherwise the
// exit code: kExitOk after printing the usage for --help, kExitUsage (message and usage on
// stderr) for an unknown or repeated option or a missing value. "--" ends the options; an
// argument starting with '-' and a digit is a value (a negative number), not an option.
int parseArgs(int argc, char** argv, int first, const CommandSpec& spec, Args& out);

// "mlod: <message>" and the command's usage line on stderr; returns kExitUsage.
int usageError(const Args& args, const char* format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

// Option values; on a malformed or out-of-range value they print the problem (usageError)
// and return false. An absent option leaves `out` untouched and returns true.
bool optionFloat(const Args& args, const char* name, float min, float max, float& out);
bool optionInteger(const Args& args, const char* name, long min, long max, long& out);
bool optionChoice(const Args& args, const char* name, const std::vector<const char*>& choices, int& out);
// The import options the command line sets (--unit); false as above.
bool importOptions(const Args& args, ImportOptions& out);

// Build options (build_options.cpp): --step, --cost, --eligibility, --tau for the mesh layer;
// with --skeleton-levels, --mesh-levels, --motion-levels for a character type. False (message
// printed) on a bad value; unset options keep their defaults.
bool parseMeshOptions(const Args& args, MeshLodOptions* out);
// The value of option `name` as a finite number > 0 into `value` (kept when the option is
// absent); false with a message naming the option otherwise.
bool parsePositive(const Args& args, const char* name, float& value);
bool parseTypeOptions(const Args& args, CharacterTypeOptions* out);

// True when the file at `path` starts with the LoD cache file's magic (told by content, not
// by name); false when it does not or cannot be read (the glTF path then reports why).
bool isCacheFile(const char* path);

int runInfo(const Args& args);
int runCook(const Args& args);
int runSkeleton(const Args& args);
int runEval(const Args& args);
int runBake(const Args& args);
int runMotion(const Args& args);
int runLod(const Args& args);

}  // namespace mlod::cli
