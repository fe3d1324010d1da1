// libFuzzer target for the BVH importer (bytes in memory -> Asset). scripts/fuzz builds and
// runs it (the `fuzz` preset); tests/fuzz/corpus/bvh holds the inputs that once failed and
// runs through fuzz_replay in every ctest.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_limits.hpp"
#include "io/bvh/bvh_document.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const mlod::ImportOptions options = mlod::fuzz::importOptions();
    mlod::Asset asset;
    const mlod::Result r =
        mlod::bvh::importText(reinterpret_cast<const char*>(data), size, "fuzz.bvh", options, mlod::Logger{}, asset);
    if (!mlod::fuzz::importKeptItsPromise(r, asset, options)) __builtin_trap();
    return 0;
}
