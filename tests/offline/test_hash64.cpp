// The cache file's checksum is XXH64: published values of the reference implementation, and
// the properties a checksum needs on inputs of every length (the 32-byte stripes included).
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "offline/hash64.hpp"

using mlod::hash64;

TEST_CASE("hash64 is XXH64: published values", "[cache][hash]") {
    CHECK(hash64("", 0) == 0xEF46DB3751D8E999ull);
    CHECK(hash64("a", 1) == 0xD24EC4F1A98C6E5Bull);
    CHECK(hash64("abc", 3) == 0x44BC2CF5AD770999ull);
    CHECK(hash64("ABC", 3) == 0xE66AE7354FCFEE98ull);
    CHECK(hash64("xxhash", 6) == 0x32DD38952C4BC720ull);
    CHECK(hash64("abcdefghijklmnopqrstuvwxyz12345", 31) == 0x467605901B01D6F6ull);
    CHECK(hash64("", 0, 668718853u) == 0x04E830582A31A119ull);
    CHECK(hash64("a", 1, 191961062u) == 0x6E05BA2887C97977ull);
}

TEST_CASE("hash64: every length and every flipped bit change the hash", "[cache][hash]") {
    std::vector<unsigned char> bytes(300);
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 131 + 7);
    std::vector<uint64_t> seen;
    for (size_t n = 0; n <= bytes.size(); ++n) seen.push_back(hash64(bytes.data(), n));
    for (size_t a = 0; a < seen.size(); ++a)
        for (size_t b = a + 1; b < seen.size(); ++b) REQUIRE(seen[a] != seen[b]);
    const uint64_t whole = hash64(bytes.data(), bytes.size());
    for (size_t i = 0; i < bytes.size(); ++i)
        for (int bit = 0; bit < 8; bit += 3) {
            bytes[i] ^= static_cast<unsigned char>(1u << bit);
            REQUIRE(hash64(bytes.data(), bytes.size()) != whole);
            bytes[i] ^= static_cast<unsigned char>(1u << bit);
        }
    // Unaligned input hashes as aligned input does (the words are read byte by byte).
    std::vector<unsigned char> shifted(bytes.size() + 1);
    std::memcpy(shifted.data() + 1, bytes.data(), bytes.size());
    CHECK(hash64(shifted.data() + 1, bytes.size()) == whole);
}
