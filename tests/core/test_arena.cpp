// LinearArena: aligned bump allocation from one block, null on exhaustion, reset, mark/rewind, move.
#include <catch2/catch.hpp>

#include <cstdint>
#include <memory_resource>
#include <utility>

#include "mlod/core/arena.hpp"

using mlod::LinearArena;

namespace {

// Counts what the arena takes from and gives back to its upstream, so leaks and double frees show.
class CountingResource : public std::pmr::memory_resource {
public:
    size_t live_bytes = 0;
    size_t allocations = 0;
    size_t deallocations = 0;

private:
    void* do_allocate(size_t bytes, size_t alignment) override {
        ++allocations;
        live_bytes += bytes;
        return std::pmr::new_delete_resource()->allocate(bytes, alignment);
    }
    void do_deallocate(void* p, size_t bytes, size_t alignment) override {
        ++deallocations;
        live_bytes -= bytes;
        std::pmr::new_delete_resource()->deallocate(p, bytes, alignment);
    }
    bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }
};

bool aligned(const void* p, size_t alignment) { return reinterpret_cast<std::uintptr_t>(p) % alignment == 0; }

}  // namespace

TEST_CASE("LinearArena aligns every allocation", "[core][arena]") {
    CountingResource upstream;
    LinearArena arena(4096, &upstream);
    REQUIRE(arena.capacity() == 4096);
    for (size_t alignment : {1u, 2u, 4u, 8u, 16u, 32u, 64u, 128u, 256u}) {
        INFO("alignment " << alignment);
        (void)arena.allocate(1, 1);  // knock the cursor off any boundary
        void* p = arena.allocate(3, alignment);
        REQUIRE(p != nullptr);
        CHECK(aligned(p, alignment));
    }
    double* d = arena.allocateArray<double>(10);
    REQUIRE(d != nullptr);
    CHECK(aligned(d, alignof(double)));
    for (int i = 0; i < 10; ++i) d[i] = i;  // the memory is usable (ASan would catch an overrun)
    CHECK(arena.allocate(8, 3) == nullptr);  // not a power of two
    CHECK(arena.allocate(8, 0) == nullptr);
}

TEST_CASE("LinearArena returns null when exhausted and never grows", "[core][arena]") {
    CountingResource upstream;
    LinearArena arena(256, &upstream);
    CHECK(upstream.allocations == 1);
    void* a = arena.allocate(200, 1);
    REQUIRE(a != nullptr);
    CHECK(arena.used() == 200);
    CHECK(arena.allocate(57, 1) == nullptr);
    CHECK(arena.used() == 200);  // a failed allocation changes nothing
    CHECK(arena.allocate(56, 1) != nullptr);
    CHECK(arena.used() == 256);
    CHECK(arena.allocate(1, 1) == nullptr);
    CHECK(arena.allocate(SIZE_MAX, 1) == nullptr);  // no overflow in the size check
    CHECK(arena.allocateArray<uint64_t>(SIZE_MAX / 4) == nullptr);
    CHECK(arena.allocateArray<uint64_t>(SIZE_MAX / 8 + 2) == nullptr);  // count * 8 wraps to 8 bytes
    CHECK(upstream.allocations == 1);

    LinearArena empty;
    CHECK(empty.capacity() == 0);
    CHECK(empty.allocate(1) == nullptr);
    LinearArena zero(0, &upstream);
    CHECK(zero.allocate(1) == nullptr);
    CHECK(upstream.allocations == 1);
}

TEST_CASE("LinearArena reset frees everything at once", "[core][arena]") {
    CountingResource upstream;
    LinearArena arena(128, &upstream);
    void* first = arena.allocate(64, 16);
    (void)arena.allocate(64, 1);
    CHECK(arena.allocate(1, 1) == nullptr);
    arena.reset();
    CHECK(arena.used() == 0);
    CHECK(arena.allocate(64, 16) == first);  // the same block, from its start
    CHECK(upstream.allocations == 1);
    CHECK(upstream.deallocations == 0);
}

TEST_CASE("LinearArena mark and rewind", "[core][arena]") {
    CountingResource upstream;
    LinearArena arena(1024, &upstream);
    (void)arena.allocate(100, 1);
    const size_t marker = arena.mark();
    CHECK(marker == 100);
    void* p = arena.allocate(300, 8);
    REQUIRE(p != nullptr);
    arena.rewind(marker);
    CHECK(arena.used() == 100);
    CHECK(arena.allocate(300, 8) == p);  // stack-like reuse
    arena.rewind(5000);                  // a marker past the cursor is ignored
    CHECK(arena.used() == 404);
    arena.rewind(0);
    CHECK(arena.used() == 0);
}

TEST_CASE("LinearArena moves its block and frees it once", "[core][arena]") {
    CountingResource upstream;
    {
        LinearArena a(512, &upstream);
        void* p = a.allocate(32, 8);
        LinearArena b(std::move(a));
        CHECK(a.capacity() == 0);
        CHECK(a.used() == 0);
        CHECK(a.allocate(1) == nullptr);
        CHECK(b.capacity() == 512);
        CHECK(b.used() == 32);
        b.rewind(0);
        CHECK(b.allocate(32, 8) == p);

        LinearArena c(64, &upstream);
        CHECK(upstream.allocations == 2);
        c = std::move(b);  // c's own block goes back upstream
        CHECK(upstream.deallocations == 1);
        CHECK(c.capacity() == 512);
        CHECK(b.capacity() == 0);
        LinearArena& self = c;
        c = std::move(self);  // self-move keeps the block
        CHECK(c.capacity() == 512);
    }
    CHECK(upstream.allocations == 2);
    CHECK(upstream.deallocations == 2);
    CHECK(upstream.live_bytes == 0);
}
