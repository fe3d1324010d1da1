// The bandwidth probe of BM_SkinningCrowdShare (bench_runtime.cpp): the stream bandwidth
// for a skinning crowd's byte mix. It reads as many bytes as the kernel's count reads
// (SkinningStream::streamBytes() over the crowd) and writes as many as it writes (the
// outputs), from and to two buffers of its own, interleaved in the same proportion at
// 64-byte granularity (Bresenham: after each written line, as many read lines as keep
// reads:writes at the crowd's ratio). Plain stores, so each written line is read for
// ownership as the kernel's are. Two long sequential streams are the easiest pattern for
// the hardware prefetchers, so the probe is a ceiling for the kernel's bytes, not a copy
// of its access pattern (a probe walking the crowd's own arrays in 64-vertex blocks
// measured slower than a plain copy: docs/skinning.md "Out of cache").
#pragma once
#include <emmintrin.h>

#include <cstddef>
#include <cstdint>
#include <memory_resource>

namespace mlod::bench {

class BandwidthProbe {
public:
    static constexpr size_t kLine = 64;

    // read_bytes / write_bytes: the kernel's totals (rounded up to whole lines). The buffers
    // come from `r` (the crowd's memory resource: the same page size as the kernel's data).
    BandwidthProbe(size_t read_bytes, size_t write_bytes, std::pmr::memory_resource* r)
        : read_lines_((read_bytes + kLine - 1) / kLine), write_lines_((write_bytes + kLine - 1) / kLine), r_(r) {
        src_ = static_cast<unsigned char*>(r_->allocate(read_lines_ * kLine, kLine));
        dst_ = static_cast<float*>(r_->allocate(write_lines_ * kLine, kLine));
        for (size_t i = 0; i < read_lines_ * kLine; ++i) src_[i] = static_cast<unsigned char>(i * 131u);
        for (size_t i = 0; i < write_lines_ * kLine / sizeof(float); ++i) dst_[i] = 0.0f;
    }
    ~BandwidthProbe() {
        r_->deallocate(src_, read_lines_ * kLine, kLine);
        r_->deallocate(dst_, write_lines_ * kLine, kLine);
    }
    BandwidthProbe(const BandwidthProbe&) = delete;
    BandwidthProbe& operator=(const BandwidthProbe&) = delete;

    size_t bytes() const noexcept { return (read_lines_ + write_lines_) * kLine; }

    // One pass (or part `part` of `parts`: its share of the written lines and the read lines
    // the interleave gives them, so the parts on their own threads make one pass); returns a
    // value derived from every byte read (the caller sinks it). The stored values change
    // every store (a loop storing one value could become a memset, which may stream past the
    // cache).
    uint32_t run(float seed, size_t part = 0, size_t parts = 1) const noexcept {
        const size_t w0 = write_lines_ * part / parts, w1 = write_lines_ * (part + 1) / parts;
        // Bresenham's state after w0 written lines: floor(w0 R / W) lines read, the rest owed
        // (no writes: the part's share of the reads).
        size_t read = write_lines_ ? w0 * read_lines_ / write_lines_ : read_lines_ * part / parts;
        size_t owed = write_lines_ ? w0 * read_lines_ - read * write_lines_ : 0;
        const size_t read_end = part + 1 == parts ? read_lines_
                                : write_lines_   ? w1 * read_lines_ / write_lines_
                                                 : read_lines_ * (part + 1) / parts;
        const unsigned char* in = src_ + read * kLine;
        float* out = dst_ + w0 * (kLine / sizeof(float));
        __m128i acc = _mm_setzero_si128();
        __m128 v = _mm_set1_ps(seed);
        const __m128 step = _mm_set1_ps(1.0f / 64.0f);
        for (size_t w = w0; w < w1; ++w) {
            for (int k = 0; k < 4; ++k) {
                _mm_storeu_ps(out + 4 * k, v);
                v = _mm_add_ps(v, step);
            }
            out += kLine / sizeof(float);
            for (owed += read_lines_; owed >= write_lines_ && read < read_end; owed -= write_lines_, ++read) {
                acc = readLine(in, acc);
                in += kLine;
            }
        }
        for (; read < read_end; ++read, in += kLine) acc = readLine(in, acc);  // no writes left: the rest are reads
        return static_cast<uint32_t>(_mm_cvtsi128_si32(acc)) ^ static_cast<uint32_t>(_mm_cvtss_si32(v));
    }

private:
    static __m128i readLine(const unsigned char* p, __m128i acc) noexcept {
        const __m128i a = _mm_load_si128(reinterpret_cast<const __m128i*>(p));
        const __m128i b = _mm_load_si128(reinterpret_cast<const __m128i*>(p + 16));
        const __m128i c = _mm_load_si128(reinterpret_cast<const __m128i*>(p + 32));
        const __m128i d = _mm_load_si128(reinterpret_cast<const __m128i*>(p + 48));
        return _mm_xor_si128(acc, _mm_or_si128(_mm_xor_si128(a, b), _mm_xor_si128(c, d)));
    }

    size_t read_lines_, write_lines_;
    std::pmr::memory_resource* r_;
    unsigned char* src_ = nullptr;
    float* dst_ = nullptr;
};

}  // namespace mlod::bench
