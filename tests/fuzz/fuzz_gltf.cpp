// libFuzzer target for the glTF importer, GLB and JSON alike (told by content, as files are):
// bytes in memory -> tinygltf -> every import stage -> Asset. External buffers are out of
// reach (no base directory), data: URIs are decoded. Seeds: samples/assets and tests/data.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_limits.hpp"
#include "io/gltf/gltf_internal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const mlod::ImportOptions options = mlod::fuzz::importOptions();
    mlod::Asset asset;
    const mlod::Result r = mlod::gltf::importBytes(data, size, "fuzz.glb", options, mlod::Logger{}, asset);
    if (!mlod::fuzz::importKeptItsPromise(r, asset, options)) __builtin_trap();
    return 0;
}
