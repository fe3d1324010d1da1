#include "support/test_support.hpp"

namespace mlod::test {

std::string assetPath(const std::string& relative) { return std::string(MLOD_ASSET_DIR) + "/" + relative; }
std::string dataPath(const std::string& relative) { return std::string(MLOD_TEST_DATA_DIR) + "/" + relative; }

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

}  // namespace mlod::test
