// Linear (bump) arena over one block: aligned allocation, reset frees everything at once.
// Builders use it for load-time scratch; the run-time uses it for per-thread frame scratch.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <new>

namespace mlod {

class LinearArena {
public:
    LinearArena() = default;
    // Takes one block of `capacity` bytes from `upstream`.
    LinearArena(std::size_t capacity, std::pmr::memory_resource* upstream);
    ~LinearArena();
    LinearArena(const LinearArena&) = delete;
    LinearArena& operator=(const LinearArena&) = delete;
    LinearArena(LinearArena&& other) noexcept;
    LinearArena& operator=(LinearArena&& other) noexcept;

    // Returns null when the block is exhausted (never grows: callers size it up front).
    void* allocate(std::size_t size, std::size_t alignment = alignof(std::max_align_t)) noexcept;

    template <class T>
    T* allocateArray(std::size_t count) noexcept {
        if (count > SIZE_MAX / sizeof(T)) return nullptr;  // sizeof(T) * count would wrap
        void* p = allocate(sizeof(T) * count, alignof(T));
        return p ? static_cast<T*>(p) : nullptr;
    }

    void reset() noexcept { used_ = 0; }
    std::size_t used() const noexcept { return used_; }
    std::size_t capacity() const noexcept { return capacity_; }
    // A marker to roll back to (stack-like use inside one build step).
    std::size_t mark() const noexcept { return used_; }
    void rewind(std::size_t marker) noexcept { if (marker <= used_) used_ = marker; }

private:
    void release() noexcept;
    std::pmr::memory_resource* upstream_ = nullptr;
    std::byte* base_ = nullptr;
    std::size_t capacity_ = 0;
    std::size_t used_ = 0;
};

}  // namespace mlod
