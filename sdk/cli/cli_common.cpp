#include <cctype>
#include <cstdio>

#include "cli.hpp"

namespace mlod::cli {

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
    const std::string* found = nullptr;
    for (const auto& o : options)
        if (o.first == name) found = &o.second;
    return found;
}

std::vector<std::string> Args::all(const char* name) const {
    std::vector<std::string> values;
    for (const auto& o : options)
        if (o.first == name) values.push_back(o.second);
    return values;
}

bool parseArgs(int argc, char** argv, int first, const std::vector<std::string>& valued, Args& out) {
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
            std::string name = a;
            bool takes_value = false;
            for (const auto& v : valued) takes_value |= v == name;
            if (takes_value) {
                if (i + 1 >= argc) {
                    std::fprintf(stderr, "mlod: option %s needs a value\n", name.c_str());
                    return false;
                }
                out.options.emplace_back(name, argv[++i]);
            } else {
                out.options.emplace_back(name, "");
            }
        } else {
            out.positional.push_back(a);
        }
    }
    return true;
}

}  // namespace mlod::cli
