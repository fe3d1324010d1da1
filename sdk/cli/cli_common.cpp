#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "cli.hpp"
#include "mlod/offline/type_cache.hpp"

namespace mlod::cli {
namespace {

const OptionSpec* findOption(const CommandSpec& spec, const std::string& name) {
    for (const OptionSpec& o : spec.options)
        if (name == o.name) return &o;
    return nullptr;
}

bool looksLikeOption(const std::string& a) {
    if (a.size() < 2 || a[0] != '-') return false;
    return !(std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.');  // -0.5 is a value
}

void printUsage(std::FILE* to, const CommandSpec& spec) { std::fprintf(to, "usage: mlod %s\n", spec.usage); }

// Metres per unit for a --unit name.
bool unitByName(const std::string& name, float& metres) {
    static const struct {
        const char* name;
        float metres;
    } kUnits[] = {{"m", 1.0f},      {"cm", 0.01f},      {"mm", 0.001f},
                  {"in", 0.0254f},  {"ft", 0.3048f},     {"cmu", kCmuBvhUnitMetres}};
    for (const auto& u : kUnits)
        if (name == u.name) {
            metres = u.metres;
            return true;
        }
    return false;
}

}  // namespace

Logger stderrLogger() {
    Logger l;
    l.fn = [](LogLevel level, const char* message, void*) {
        const char* tag = level == LogLevel::Error ? "error" : level == LogLevel::Warning ? "warning" : "info";
        std::fprintf(stderr, "mlod: %s: %s\n", tag, message);
    };
    return l;
}

bool Args::has(const char* name) const {
    for (const auto& o : options)
        if (o.first == name) return true;
    return false;
}

const std::string* Args::get(const char* name) const {
    for (const auto& o : options)
        if (o.first == name) return &o.second;  // the parser admits one occurrence
    return nullptr;
}

std::vector<std::string> Args::all(const char* name) const {
    std::vector<std::string> values;
    for (const auto& o : options)
        if (o.first == name) values.push_back(o.second);
    return values;
}

int parseArgs(int argc, char** argv, int first, const CommandSpec& spec, Args& out) {
    out.command = &spec;
    bool options_ended = false;
    for (int i = first; i < argc; ++i) {
        const std::string a = argv[i];
        if (options_ended || !looksLikeOption(a)) {
            out.positional.push_back(a);
            continue;
        }
        if (a == "--") {
            options_ended = true;
            continue;
        }
        if (a == "--help" || a == "-h") {
            printUsage(stdout, spec);
            return kExitOk;
        }
        const OptionSpec* o = findOption(spec, a);
        if (!o) return usageError(out, "unknown option '%s' for 'mlod %s'", a.c_str(), spec.name);
        if (o->kind != OptionKind::Repeated && out.has(o->name))
            return usageError(out, "option %s given twice", o->name);
        if (o->kind == OptionKind::Flag) {
            out.options.emplace_back(a, "");
            continue;
        }
        if (i + 1 >= argc) return usageError(out, "option %s needs a value", o->name);
        out.options.emplace_back(a, argv[++i]);
    }
    return -1;
}

int usageError(const Args& args, const char* format, ...) {
    char message[1024];
    va_list ap;
    va_start(ap, format);
    std::vsnprintf(message, sizeof message, format, ap);
    va_end(ap);
    std::fprintf(stderr, "mlod: error: %s\n", message);
    if (args.command) printUsage(stderr, *args.command);
    return kExitUsage;
}

bool optionFloat(const Args& args, const char* name, float min, float max, float& out) {
    const std::string* text = args.get(name);
    if (!text) return true;
    errno = 0;
    char* end = nullptr;
    const float v = std::strtof(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < min || v > max) {
        usageError(args, "%s '%s' is not a number in [%g, %g]", name, text->c_str(), static_cast<double>(min),
                   static_cast<double>(max));
        return false;
    }
    out = v;
    return true;
}

bool optionInteger(const Args& args, const char* name, long min, long max, long& out) {
    const std::string* text = args.get(name);
    if (!text) return true;
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || errno != 0 || v < min || v > max) {
        usageError(args, "%s must be an integer in [%ld, %ld], not '%s'", name, min, max, text->c_str());
        return false;
    }
    out = v;
    return true;
}

bool optionChoice(const Args& args, const char* name, const std::vector<const char*>& choices, int& out) {
    const std::string* text = args.get(name);
    if (!text) return true;
    std::string list;
    for (size_t i = 0; i < choices.size(); ++i) {
        if (*text == choices[i]) {
            out = static_cast<int>(i);
            return true;
        }
        list += (i ? ", " : "") + std::string(choices[i]);
    }
    usageError(args, "%s '%s' is not one of %s", name, text->c_str(), list.c_str());
    return false;
}

bool importOptions(const Args& args, ImportOptions& out) {
    const std::string* unit = args.get(kUnitOption.name);
    if (!unit) return true;
    float metres = 0.0f;
    if (!unitByName(*unit, metres)) {
        errno = 0;
        char* end = nullptr;
        metres = std::strtof(unit->c_str(), &end);
        if (unit->empty() || *end != '\0' || errno != 0 || !std::isfinite(metres) || !(metres > 0.0f)) {
            usageError(args, "--unit '%s' is neither m, cm, mm, in, ft, cmu nor a positive number of metres",
                       unit->c_str());
            return false;
        }
    }
    out.bvh_unit_metres = metres;
    return true;
}

bool isCacheFile(const char* path) {
    unsigned char head[8] = {};
    std::FILE* f = std::fopen(path, "rb");
    if (!f) return false;
    const size_t n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    return isTypeCache(head, n);
}

bool parsePositive(const Args& args, const char* name, float& value) {
    const std::string* text = args.get(name);
    if (!text) return true;
    char* end = nullptr;
    errno = 0;
    const float v = std::strtof(text->c_str(), &end);
    if (errno != 0 || !end || *end != '\0' || !(v > 0.0f) || !std::isfinite(v)) {
        std::fprintf(stderr, "mlod: error: %s '%s' is not a positive number\n", name, text->c_str());
        return false;
    }
    value = v;
    return true;
}

}  // namespace mlod::cli
