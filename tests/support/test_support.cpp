#include "support/test_support.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace mlod::test {

std::string assetPath(const std::string& relative) { return std::string(MLOD_ASSET_DIR) + "/" + relative; }
std::string dataPath(const std::string& relative) { return std::string(MLOD_TEST_DATA_DIR) + "/" + relative; }

bool swept(const std::string& relative) {
    const char* sanitized = std::getenv("MLOD_TEST_SANITIZED");
    if (!sanitized || std::strcmp(sanitized, "1") != 0) return true;
    static const std::vector<std::string> subset = [] {
        std::vector<std::string> files;
        std::ifstream in(dataPath("sanitizer_sweep.txt"));
        for (std::string line; std::getline(in, line);)
            if (!line.empty() && line[0] != '#') files.push_back(line);
        if (files.empty()) std::fprintf(stderr, "tests/data/sanitizer_sweep.txt: missing or empty; every file is swept\n");
        return files;
    }();
    if (subset.empty()) return true;
    return std::find(subset.begin(), subset.end(), relative) != subset.end();
}

Logger CapturedLog::logger() {
    Logger l;
    l.fn = [](LogLevel level, const char* message, void* user) {
        static_cast<CapturedLog*>(user)->entries.push_back({level, message});
    };
    l.user_data = this;
    return l;
}

bool CapturedLog::contains(const std::string& needle) const {
    for (const Entry& e : entries)
        if (e.text.find(needle) != std::string::npos) return true;
    return false;
}

size_t CapturedLog::count(LogLevel level) const {
    size_t n = 0;
    for (const Entry& e : entries) n += e.level == level;
    return n;
}

std::string CapturedLog::joined() const {
    std::string all;
    for (const Entry& e : entries) all += e.text + "\n";
    return all;
}

void scaleLengths(Asset& a, float s) {
    for (Vec3& p : a.mesh.positions) p *= s;
    for (Transform& t : a.skeleton.bind_local) t.translation *= s;
    for (Mat4& m : a.skeleton.inverse_bind) m[3] = Vec4(Vec3(m[3]) * s, 1.0f);
    for (Clip& c : a.clips)
        for (Transform& t : c.keys) t.translation *= s;
}

}  // namespace mlod::test
