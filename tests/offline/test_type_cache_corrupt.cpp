// Corrupt cache files are refused cleanly with the right code and a message naming the file:
// truncated at many lengths, flipped bytes, another version, magic or layout, and (with the
// checksums recomputed so the structural checks are reached) truncated payloads, huge counts
// and out-of-range indices. No input crashes (the asan preset runs these too).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "offline/cache_fields.hpp"
#include "type_cache_test_util.hpp"

using namespace mlod;

namespace {

const test::BuiltType& small() {
    static const test::BuiltType* b = test::buildAndCook("rigged-figure/RiggedFigure.glb").release();
    return *b;
}

Result load(const std::vector<unsigned char>& bytes, test::CapturedLog* log = nullptr) {
    CharacterType t;
    return loadTypeCache(bytes.data(), bytes.size(), InputLimits{}, "forged.mlod", log ? log->logger() : Logger{}, t);
}

// Payload offset of the count of the array at `member` (a member of small().type).
size_t countOffset(const void* member) {
    CacheWriter w(nullptr);
    w.watch(member);
    w(const_cast<CharacterType&>(small().type));
    REQUIRE(w.watchedOffset() != SIZE_MAX);
    return kTypeCacheHeaderBytes + w.watchedOffset();
}

void put32(std::vector<unsigned char>& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<unsigned char>(v >> (8 * i));
}
void put64(std::vector<unsigned char>& b, size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = static_cast<unsigned char>(v >> (8 * i));
}

// The file with element 0 of the uint32/int32 array at `member` set to `value`, resealed.
std::vector<unsigned char> withFirstElement(const void* member, uint32_t value) {
    std::vector<unsigned char> b = small().bytes;
    put32(b, countOffset(member) + 8, value);
    REQUIRE(resealTypeCache(b.data(), b.size()));
    return b;
}

}  // namespace

TEST_CASE("cache: the file as written loads, and a resealed copy is the same file", "[cache]") {
    std::vector<unsigned char> b = small().bytes;
    REQUIRE(load(b) == Result::Ok);
    REQUIRE(resealTypeCache(b.data(), b.size()));
    CHECK(b == small().bytes);
    CHECK(isTypeCache(b.data(), b.size()));
}

TEST_CASE("cache: truncated files are refused at every length", "[cache]") {
    const std::vector<unsigned char>& full = small().bytes;
    std::vector<size_t> lengths;
    for (size_t n = 1; n < 200; ++n) lengths.push_back(n);
    for (size_t n = 200; n < full.size(); n += 1 + full.size() / 300) lengths.push_back(n);
    lengths.push_back(full.size() - 1);
    for (size_t n : lengths) {
        std::vector<unsigned char> b(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
        INFO("length " << n);
        CHECK(load(b) == Result::InvalidFormat);
        // Resealed: the header agrees, so the reader itself meets the end of the bytes.
        if (n >= kTypeCacheHeaderBytes) {
            REQUIRE(resealTypeCache(b.data(), b.size()));
            const Result r = load(b);
            CHECK((r == Result::InvalidFormat || r == Result::InvalidData));
        }
    }
}

TEST_CASE("cache: flipped bytes fail the checksums; resealed they are refused or load, never crash", "[cache]") {
    const std::vector<unsigned char>& full = small().bytes;
    for (size_t at = 0; at < full.size(); at += 1 + (at < 64 ? 0 : full.size() / 400)) {
        std::vector<unsigned char> b = full;
        b[at] ^= 0x5A;
        INFO("byte " << at);
        const Result r = load(b);
        if (at >= 8 && at < 12)
            CHECK(r == Result::VersionMismatch);
        else
            CHECK(r == Result::InvalidFormat);
        if (at >= kTypeCacheHeaderBytes) {
            REQUIRE(resealTypeCache(b.data(), b.size()));
            const Result again = load(b);
            CHECK((again == Result::Ok || again == Result::InvalidFormat || again == Result::InvalidData ||
                   again == Result::LimitExceeded));
        }
    }
}

TEST_CASE("cache: another magic, version or layout is refused with its code and a message", "[cache]") {
    {
        std::vector<unsigned char> b = small().bytes;
        b[0] = 'X';
        test::CapturedLog log;
        CHECK(load(b, &log) == Result::InvalidFormat);
        CHECK(log.contains("forged.mlod: not an mlod cache file"));
        CHECK(!isTypeCache(b.data(), b.size()));
    }
    {
        std::vector<unsigned char> b = small().bytes;
        put32(b, 8, kTypeCacheFormatVersion + 1);
        REQUIRE(resealTypeCache(b.data(), b.size()));
        test::CapturedLog log;
        CHECK(load(b, &log) == Result::VersionMismatch);
        CHECK(log.contains(("forged.mlod: cache file format version " + std::to_string(kTypeCacheFormatVersion + 1)).c_str()));
    }
    {
        std::vector<unsigned char> b = small().bytes;
        put64(b, 16, typeCacheLayoutFingerprint() ^ 1u);
        REQUIRE(resealTypeCache(b.data(), b.size()));
        test::CapturedLog log;
        CHECK(load(b, &log) == Result::VersionMismatch);
        CHECK(log.contains("another data layout"));
    }
    {
        std::vector<unsigned char> b = small().bytes;
        b[kTypeCacheHeaderBytes + 100] ^= 1;
        test::CapturedLog log;
        CHECK(load(b, &log) == Result::InvalidFormat);
        CHECK(log.contains("forged.mlod: cache file: payload checksum mismatch"));
    }
}

TEST_CASE("cache: huge counts are refused before anything is allocated", "[cache]") {
    const CharacterType& t = small().type;
    const void* members[] = {&t.mesh().triangles, &t.mesh().records, &t.motion(0).levels, &t.skeleton().names,
                             &t.sharedLevels().indices};
    for (const void* m : members)
        for (uint64_t count : {uint64_t(1) << 40, ~uint64_t(0), uint64_t(1) << 28}) {
            std::vector<unsigned char> b = small().bytes;
            put64(b, countOffset(m), count);
            REQUIRE(resealTypeCache(b.data(), b.size()));
            test::CapturedLog log;
            CHECK(load(b, &log) == Result::InvalidFormat);
            CHECK(log.contains("elements of"));
        }
}

TEST_CASE("cache: out-of-range indices and broken trees are refused as invalid data", "[cache]") {
    const CharacterType& t = small().type;
    const uint32_t vertices = t.mesh().vertexCount();
    struct Case {
        const void* member;
        uint32_t value;
        const char* message;
    };
    const Case cases[] = {
        {&t.mesh().triangles, vertices, "mesh triangles[0]"},
        {&t.sharedLevels().indices, vertices + 7, "shared indices[0]"},
        {&t.skeleton().parents, 5, "joint 0 has parent 5"},
        {&t.mesh().dependencies, 0xFFFFFFF0u, "record"},
        {&t.mesh().records, vertices * 2, "record vertices 0"},
        {&t.sharedLevels().level_first, 3, "shared level_first"},
        {&t.mesh().vertices.joints, 0xFFFFu, "mesh joints[0]"},
        {&t.skeletonLod().graph().subChains(), 0xFFFFu, "sub-chain"},
        {&t.driftProfiles(), 0x3F800000u, "drift profile of clip 0 is not a prefix sum"},  // 1.0f first
        {&t.velocityChangeProfiles(), 0x3F800000u, "velocity-change profile of clip 0 is not a prefix sum"},
        {&t.bakedClips(), 7, "baked clip 0: samples [7,"},  // first_sample past the rows' order
    };
    for (const Case& c : cases) {
        test::CapturedLog log;
        INFO(c.message);
        const std::vector<unsigned char> b = c.member == &t.mesh().vertices.joints
                                                 ? [&] {
                                                       std::vector<unsigned char> f = small().bytes;
                                                       const size_t at = countOffset(c.member) + 8;
                                                       f[at] = 0xFF;  // uint16 joint ids
                                                       f[at + 1] = 0xFF;
                                                       REQUIRE(resealTypeCache(f.data(), f.size()));
                                                       return f;
                                                   }()
                                                 : withFirstElement(c.member, c.value);
        CHECK(load(b, &log) == Result::InvalidData);
        INFO(log.joined());
        CHECK(log.contains(c.message));
        CHECK(log.contains("forged.mlod: cache file:"));
    }
}

TEST_CASE("cache: a bounding radius that is not finite and positive is refused", "[cache]") {
    // The float serialized just before the drift profiles' count (cache_fields.hpp), checked
    // to be the type's radius before it is forged.
    const size_t at = countOffset(&small().type.driftProfiles()) - 8;
    float stored = 0.0f;
    std::memcpy(&stored, small().bytes.data() + at, 4);
    REQUIRE(stored == small().type.boundingRadius());
    for (float forged : {std::nanf(""), 0.0f, -1.0f, INFINITY}) {
        std::vector<unsigned char> b = small().bytes;
        uint32_t bits = 0;
        std::memcpy(&bits, &forged, 4);
        put32(b, at, bits);
        REQUIRE(resealTypeCache(b.data(), b.size()));
        test::CapturedLog log;
        CHECK(load(b, &log) == Result::InvalidData);
        CHECK(log.contains("forged.mlod: cache file: bounding radius"));
    }
}

TEST_CASE("cache: a file past the input limits is refused as such", "[cache]") {
    InputLimits limits;
    limits.max_joints = 4;
    CharacterType t;
    test::CapturedLog log;
    CHECK(loadTypeCache(small().bytes.data(), small().bytes.size(), limits, "limited.mlod", log.logger(), t) ==
          Result::LimitExceeded);
    CHECK(log.contains("limits.max_joints"));
}
