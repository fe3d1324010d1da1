// Min-heap of 64-bit collapse candidates with four children per node: half the levels of
// a binary heap and the four children share a cache line. The keys are unique, so it pops
// in exactly the order of any other exact min-heap. Internal to the mesh module.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory_resource>
#include <vector>

namespace mlod {

class CandidateHeap {
public:
    explicit CandidateHeap(std::pmr::memory_resource* r = std::pmr::get_default_resource()) : items_(r) {}
    void reserve(size_t n) { items_.reserve(n); }
    bool empty() const noexcept { return items_.empty(); }
    // Before heapify(): gathers without ordering.
    void pushUnordered(uint64_t key) { items_.push_back(key); }
    void heapify() {
        const size_t n = items_.size();
        if (n < 2) return;
        for (size_t i = (n - 2) / kArity + 1; i-- > 0;) siftDown(i, items_[i]);
    }
    void push(uint64_t key) {
        size_t i = items_.size();
        items_.push_back(key);
        uint64_t* h = items_.data();
        while (i > 0) {
            const size_t parent = (i - 1) / kArity;
            if (h[parent] <= key) break;
            h[i] = h[parent];
            i = parent;
        }
        h[i] = key;
    }
    size_t size() const noexcept { return items_.size(); }
    uint64_t top() const noexcept { return items_[0]; }  // the smallest key (not empty)
    // Drops every key for which `dead(key)` holds and restores the heap (linear time).
    template <class Dead>
    void removeIf(Dead dead) {
        size_t kept = 0;
        for (const uint64_t key : items_)
            if (!dead(key)) items_[kept++] = key;
        items_.resize(kept);
        heapify();
    }
    // Floyd's pop: the hole left at the top sinks along the smaller children to a leaf
    // (no comparison with the moved key on the way down), then the last key rises from there.
    uint64_t pop() {
        uint64_t* h = items_.data();
        const uint64_t top = h[0];
        const size_t n = items_.size() - 1;
        const uint64_t key = h[n];
        items_.pop_back();
        if (n == 0) return top;
        size_t i = 0;
        for (;;) {
            const size_t first = kArity * i + 1;
            if (first >= n) break;
            const size_t best = smallestChild(h, first, n);
            const uint64_t best_key = h[best];
            h[i] = best_key;
            i = best;
        }
        while (i > 0) {
            const size_t parent = (i - 1) / kArity;
            if (h[parent] <= key) break;
            h[i] = h[parent];
            i = parent;
        }
        h[i] = key;
        return top;
    }

private:
    static constexpr size_t kArity = 4;
    // The smallest of the (up to kArity) children starting at `first` of a heap of n keys
    // (branch-free selection: the comparisons are unpredictable).
    static size_t smallestChild(const uint64_t* h, size_t first, size_t n) noexcept {
        size_t best = first;
        uint64_t best_key = h[first];
        const size_t end = first + kArity < n ? first + kArity : n;
        for (size_t c = first + 1; c < end; ++c) {
            const bool smaller = h[c] < best_key;
            best = smaller ? c : best;
            best_key = smaller ? h[c] : best_key;
        }
        return best;
    }
    void siftDown(size_t i, uint64_t key) {
        uint64_t* h = items_.data();
        const size_t n = items_.size();
        for (;;) {
            const size_t first = kArity * i + 1;
            if (first >= n) break;
            const size_t best = smallestChild(h, first, n);
            const uint64_t best_key = h[best];
            if (key <= best_key) break;
            h[i] = best_key;
            i = best;
        }
        h[i] = key;
    }
    std::pmr::vector<uint64_t> items_;
};

}  // namespace mlod
