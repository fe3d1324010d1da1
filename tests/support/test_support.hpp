// Helpers shared by the test suites: asset paths and a logger that records messages.
#pragma once
#include <string>
#include <vector>

#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"

namespace mlod::test {

// Path of a bundled asset, e.g. assetPath("cesium-man/CesiumMan.glb").
std::string assetPath(const std::string& relative);
// Path under tests/data, e.g. dataPath("bad/empty.glb").
std::string dataPath(const std::string& relative);
// Whether an every-asset sweep visits `relative` (a path under samples/assets) in this run: every
// file, except in a sanitizer run (MLOD_TEST_SANITIZED=1, set by the asan and tsan test presets),
// which visits the files listed in tests/data/sanitizer_sweep.txt.
bool swept(const std::string& relative);

// Every length of `a` times s (a centimetre rig for s = 100): mesh positions, bind translations,
// the inverse binds' translations and every clip key's translation.
void scaleLengths(Asset& a, float s);

// Collects every message; `logger()` hands out a Logger bound to this object.
struct CapturedLog {
    struct Entry {
        LogLevel level;
        std::string text;
    };
    std::vector<Entry> entries;
    Logger logger();
    bool contains(const std::string& needle) const;
    size_t count(LogLevel level) const;
    std::string joined() const;  // every message, one per line (for failure output)
};

}  // namespace mlod::test
