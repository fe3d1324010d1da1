// libFuzzer target for the LoD cache file loader: the bytes as a file, and the same bytes
// with both checksums recomputed (so mutations reach the structural checks, not only the
// checksum). An accepted file must be canonical (written again, the same bytes) and must
// run: a crowd frame in both mesh modes over it, with every output. Seeds: cache files of
// small bundled assets (tests/fuzz/corpus/cache).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz/fuzz_limits.hpp"
#include "mlod/offline/type_cache.hpp"
#include "mlod/runtime/crowd_context.hpp"

namespace {

void runFrame(const mlod::CharacterType& type, mlod::CrowdMeshMode mode) {
    using namespace mlod;
    CrowdContext ctx;
    CrowdContextOptions o;
    o.max_characters = 4;
    o.mesh_mode = mode;
    if (!ok(ctx.create(type, o, Logger{}))) __builtin_trap();
    std::vector<CharacterId> ids;
    for (uint32_t i = 0; i < 4; ++i) {
        CharacterDesc d;
        d.clip = i % type.clipCount();
        d.position = Vec3(0.0f, 0.0f, 2.0f + 30.0f * static_cast<float>(i));
        d.time = 0.3f * static_cast<float>(i);
        CharacterId id = kNoCharacter;
        if (!ok(ctx.spawn(d, &id))) __builtin_trap();
        ids.push_back(id);
    }
    std::vector<unsigned char> scratch(ctx.scratchBytes());
    std::vector<uint32_t> indices(3 * static_cast<size_t>(type.mesh().totalTriangleCount()) + 3);
    std::vector<float> positions(3 * static_cast<size_t>(type.mesh().vertexCount()));
    for (uint32_t f = 0; f < 2; ++f) {
        CrowdFrame frame;
        frame.dt = 0.4f;
        if (!ok(ctx.beginFrame(frame)) || !ok(ctx.updateRange(0, ctx.slotCount(), scratch.data(), scratch.size())))
            __builtin_trap();
        for (CharacterId id : ids) {
            size_t written = 0;
            const Mat4* palette = nullptr;
            SkinningOutput out;
            out.positions = positions.data();
            if (!ok(ctx.writeIndices(id, indices.data(), indices.size(), &written)) || !ok(ctx.palette(id, &palette)) ||
                !ok(ctx.skin(id, scratch.data(), scratch.size(), out, type.mesh().vertexCount())))
                __builtin_trap();
        }
    }
}

void loadAndRun(const unsigned char* data, size_t size) {
    using namespace mlod;
    InputLimits limits = fuzz::importOptions().limits;
    CharacterType type;
    if (!ok(loadTypeCache(data, size, limits, "fuzz.mlod", Logger{}, type))) return;
    std::vector<unsigned char> again(typeCacheSize(type));
    if (again.size() != size || !ok(writeTypeCache(type, again.data(), again.size(), Logger{})) ||
        std::memcmp(again.data(), data, size) != 0)
        __builtin_trap();  // an accepted file is canonical
    runFrame(type, CrowdMeshMode::SharedLevels);
    runFrame(type, CrowdMeshMode::Incremental);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    loadAndRun(data, size);
    if (size >= mlod::kTypeCacheHeaderBytes && mlod::isTypeCache(data, size)) {
        std::vector<unsigned char> sealed(data, data + size);
        mlod::resealTypeCache(sealed.data(), sealed.size());
        loadAndRun(sealed.data(), sealed.size());
    }
    return 0;
}
