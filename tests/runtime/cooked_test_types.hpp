// Character types for the runtime tests, built once per ctest run instead of once per test
// process. ctest runs every test case in its own process, and building a default type of a
// bundled asset is most of a case's time (about 1 s in release, 5-20 s under ASan). When
// MLOD_TEST_COOKED_TYPES names a directory (tests/CMakeLists.txt sets it and empties it at the
// start of every ctest run, so a copy never outlives the code that cooked it), the first process
// that needs a type builds it and saves its cache file there; later processes load that file.
// The cache round-trip tests (tests/offline) check that a loaded type equals the built one.
// Without the variable (a test binary run by hand) every process builds its own.
#pragma once
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>

#include "mlod/offline/character_type.hpp"
#include "mlod/offline/type_cache.hpp"

namespace mlod::test {

// Builds `out` from `asset` with default options under `key` (its name in messages), or loads
// the copy another test process cooked for the same key.
inline void buildOrLoadDefaultType(const Asset& asset, const std::string& key, CharacterType& out) {
    const char* dir = std::getenv("MLOD_TEST_COOKED_TYPES");
    if (!dir || !*dir) {
        REQUIRE(out.build(asset, CharacterTypeOptions{}, key.c_str(), Logger{}) == Result::Ok);
        return;
    }
    std::string file = key;
    for (char& c : file)
        if (c == '/' || c == '\\' || c == ':') c = '_';
    const std::filesystem::path path = std::filesystem::path(dir) / (file + ".mlod");
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
        REQUIRE(loadTypeCacheFile(path.string().c_str(), InputLimits{}, Logger{}, out) == Result::Ok);
        return;
    }
    REQUIRE(out.build(asset, CharacterTypeOptions{}, key.c_str(), Logger{}) == Result::Ok);
    // Written aside and renamed: a process that runs at the same time never reads half a file
    // (two may both build; the last rename wins with the same bytes).
    std::filesystem::create_directories(dir, ec);
    const std::string unique =
        std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + "-" +
        std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
    const std::filesystem::path aside = path.string() + "." + unique + ".tmp";
    REQUIRE(saveTypeCache(out, aside.string().c_str(), Logger{}) == Result::Ok);
    std::filesystem::rename(aside, path, ec);
    REQUIRE(!ec);
}

}  // namespace mlod::test
