// A bump allocator over one anonymous mapping advised for transparent huge pages (2 MB on
// x86-64 Linux; MADV_HUGEPAGE, which the kernel honours in THP "madvise" mode as in
// "always"): the out-of-cache benchmarks place a crowd's streams and outputs in it to
// measure what 2 MB pages give the kernel against 4 KB ones (docs/skinning.md "Out of
// cache"). Memory is returned when the arena is destroyed; deallocate() does nothing.
// Elsewhere than Linux it maps nothing and reports every allocation as failed.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory_resource>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mlod::bench {

class HugePageArena final : public std::pmr::memory_resource {
public:
    static constexpr size_t kHugePage = size_t{2} << 20;

    // Reserves `bytes` (rounded up to 2 MB) of address space; pages are taken as touched.
    explicit HugePageArena(size_t bytes) {
#if defined(__linux__)
        size_ = (bytes + kHugePage - 1) / kHugePage * kHugePage;
        // Over-map by one huge page so the start can be aligned to 2 MB.
        void* p = mmap(nullptr, size_ + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE,
                       -1, 0);
        if (p == MAP_FAILED) {
            size_ = 0;
            return;
        }
        map_ = static_cast<unsigned char*>(p);
        base_ = reinterpret_cast<unsigned char*>((reinterpret_cast<uintptr_t>(map_) + kHugePage - 1) & ~(kHugePage - 1));
        advised_ = madvise(base_, size_, MADV_HUGEPAGE) == 0;
#endif
    }
    ~HugePageArena() override {
#if defined(__linux__)
        if (map_) munmap(map_, size_ + kHugePage);
#endif
    }
    HugePageArena(const HugePageArena&) = delete;
    HugePageArena& operator=(const HugePageArena&) = delete;

    bool advised() const noexcept { return advised_; }
    size_t used() const noexcept { return used_; }

    // AnonHugePages of this process in MiB (/proc/self/smaps_rollup): whether the kernel
    // gave huge pages at all (it may not, e.g. when memory is fragmented). -1 if unknown.
    static double processHugeMiB() {
        double kib = -1.0;
#if defined(__linux__)
        if (FILE* f = std::fopen("/proc/self/smaps_rollup", "r")) {
            char line[256];
            while (std::fgets(line, sizeof line, f))
                if (std::strncmp(line, "AnonHugePages:", 14) == 0) kib = std::strtod(line + 14, nullptr);
            std::fclose(f);
        }
#endif
        return kib < 0.0 ? -1.0 : kib / 1024.0;
    }

private:
    void* do_allocate(size_t bytes, size_t alignment) override {
        const size_t at = (used_ + alignment - 1) / alignment * alignment;
        if (!base_ || at + bytes > size_) throw std::bad_alloc();
        used_ = at + bytes;
        return base_ + at;
    }
    void do_deallocate(void*, size_t, size_t) override {}
    bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }

    unsigned char* map_ = nullptr;
    unsigned char* base_ = nullptr;
    size_t size_ = 0, used_ = 0;
    bool advised_ = false;
};

}  // namespace mlod::bench
