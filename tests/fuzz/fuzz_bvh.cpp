// libFuzzer target for the BVH importer (bytes in memory -> Asset). Not part of the default build:
//   clang++-14 -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -I sdk/include -I sdk/src \
//     tests/fuzz/fuzz_bvh.cpp sdk/src/io/bvh/*.cpp sdk/src/core/*.cpp sdk/src/io/load_asset.cpp -o fuzz_bvh
//   ./fuzz_bvh -max_len=4096 tests/data/bad tests/data/bvh
#include <cstddef>
#include <cstdint>

#include "io/bvh/bvh_document.hpp"
#include "mlod/io/import.hpp"

namespace mlod {
// load_asset.cpp dispatches to glTF too; the fuzzer never reaches it.
Result importGltf(const char*, const ImportOptions&, const Logger&, Asset&) { return Result::Unsupported; }
}  // namespace mlod

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    mlod::Asset asset;
    const mlod::Result r =
        mlod::bvh::importText(reinterpret_cast<const char*>(data), size, "fuzz.bvh", mlod::Logger{}, asset);
    // Failure leaves the asset empty; success leaves a valid one.
    if (r != mlod::Result::Ok && (asset.skeleton.jointCount() != 0 || !asset.clips.empty())) __builtin_trap();
    if (r == mlod::Result::Ok && !mlod::ok(mlod::validateAsset(asset, "fuzz", mlod::Logger{}))) __builtin_trap();
    return 0;
}
