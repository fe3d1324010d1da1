#include "mlod/core/arena.hpp"

#include <utility>

namespace mlod {

LinearArena::LinearArena(std::size_t capacity, std::pmr::memory_resource* upstream)
    : upstream_(upstream), capacity_(capacity) {
    if (capacity_ > 0) base_ = static_cast<std::byte*>(upstream_->allocate(capacity_, 64));
}

LinearArena::~LinearArena() { release(); }

LinearArena::LinearArena(LinearArena&& other) noexcept
    : upstream_(std::exchange(other.upstream_, nullptr)),
      base_(std::exchange(other.base_, nullptr)),
      capacity_(std::exchange(other.capacity_, 0)),
      used_(std::exchange(other.used_, 0)) {}

LinearArena& LinearArena::operator=(LinearArena&& other) noexcept {
    if (this != &other) {
        release();
        upstream_ = std::exchange(other.upstream_, nullptr);
        base_ = std::exchange(other.base_, nullptr);
        capacity_ = std::exchange(other.capacity_, 0);
        used_ = std::exchange(other.used_, 0);
    }
    return *this;
}

void LinearArena::release() noexcept {
    if (base_) upstream_->deallocate(base_, capacity_, 64);
    base_ = nullptr;
    capacity_ = used_ = 0;
}

void* LinearArena::allocate(std::size_t size, std::size_t alignment) noexcept {
    if (alignment == 0 || (alignment & (alignment - 1)) != 0) return nullptr;
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(base_) + used_;
    const std::uintptr_t aligned = (start + alignment - 1) & ~(std::uintptr_t(alignment) - 1);
    const std::size_t offset = static_cast<std::size_t>(aligned - reinterpret_cast<std::uintptr_t>(base_));
    if (!base_ || offset > capacity_ || size > capacity_ - offset) return nullptr;
    used_ = offset + size;
    return base_ + offset;
}

}  // namespace mlod
