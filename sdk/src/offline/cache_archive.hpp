// The archives the type cache's one visitor (cache_fields.hpp) drives: a writer (also a
// sizer), a bounds-checked reader, a schema hasher (the layout fingerprint) and the minimal
// encoded size of a struct (what bounds an array count by the bytes left).
//
// Encoding (docs/cache_format.md): little-endian whatever the host. Integers and enums of
// 1, 2 or 4 bytes, bools and floats take 4 bytes; 8-byte values and every array or string
// start at a multiple of 8 (zero padding). An array is a u64 count, then its elements:
// a "blob" element (CacheBlob below: fixed words, no padding) as raw words, so loading it
// is one memcpy on a little-endian host; any other element through the visitor.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <type_traits>

#include "mlod/core/containers.hpp"
#include "mlod/core/result.hpp"
#include "offline/hash64.hpp"

namespace mlod {

// A struct's fields through its archive: CacheAccess::fields (cache_fields.hpp defines it).
template <class A, class T>
void cacheVisit(A& a, T& x);

// Element types stored as raw words: `word` bytes each, sizeof(T) a multiple of it, no padding.
template <class T, class = void>
struct CacheBlob {
    static constexpr size_t word = 0;
};
template <class T>
struct CacheBlob<T, std::enable_if_t<std::is_arithmetic_v<T> || std::is_enum_v<T>>> {
    static constexpr size_t word = sizeof(T);
};
#define MLOD_CACHE_BLOB(T, W, SIZE)                                              \
    template <>                                                                  \
    struct CacheBlob<T> {                                                        \
        static constexpr size_t word = W;                                        \
        static_assert(sizeof(T) == (SIZE), "cache blob " #T " has padding or a new field"); \
    }

template <class T>
struct IsArray : std::false_type {};
template <class E>
struct IsArray<Array<E>> : std::true_type {};

constexpr bool kHostLittleEndian =
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    false;
#else
    true;
#endif

// Reverses each `word`-byte group of [p, p + n) (big-endian hosts only).
inline void swapWords(unsigned char* p, size_t n, size_t word) noexcept {
    if (kHostLittleEndian || word < 2) return;
    for (size_t i = 0; i + word <= n; i += word)
        for (size_t a = 0, b = word - 1; a < b; ++a, --b) {
            const unsigned char t = p[i + a];
            p[i + a] = p[i + b];
            p[i + b] = t;
        }
}

// Dispatch shared by every archive: arrays, strings, fixed arrays, scalars, structs.
template <class Derived>
class CacheArchive {
public:
    template <class T>
    void operator()(T& x) {
        Derived& self = static_cast<Derived&>(*this);
        if constexpr (std::is_same_v<std::remove_const_t<T>, String>) {
            self.string(x);
        } else if constexpr (IsArray<std::remove_const_t<T>>::value) {
            self.array(x);
        } else if constexpr (std::is_array_v<T>) {
            for (auto& e : x) (*this)(e);
        } else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
            self.scalar(x);
        } else {
            cacheVisit(self, x);
        }
    }
};

// 8-byte values and sizes (size_t is 8 bytes on disk on every host, 4 bytes or 8 in memory).
template <class T>
constexpr bool kWideScalar = sizeof(T) == 8 || std::is_same_v<T, size_t>;

// On-disk width of a scalar: 8 for wide values, 4 otherwise.
template <class T>
constexpr size_t scalarBytes() {
    return kWideScalar<T> ? 8 : 4;
}

// Writes the encoding into `out` (capacity checked by the caller: size() first with out null).
class CacheWriter : public CacheArchive<CacheWriter> {
public:
    explicit CacheWriter(unsigned char* out) noexcept : out_(out) {}
    size_t size() const noexcept { return pos_; }
    // Where the count of the array or string at `member` lands (tests forge files with it).
    void watch(const void* member) noexcept { watch_ = member; }
    size_t watchedOffset() const noexcept { return watched_at_; }

    template <class T>
    void scalar(const T& x) {
        if constexpr (std::is_enum_v<T>) {
            scalar(static_cast<std::underlying_type_t<T>>(x));
        } else if constexpr (std::is_same_v<T, bool>) {
            scalar(static_cast<uint32_t>(x ? 1u : 0u));
        } else if constexpr (kWideScalar<T>) {
            align8();
            const uint64_t w = static_cast<uint64_t>(x);
            put(&w, 8, 8);
        } else if constexpr (sizeof(T) == 4) {
            put(&x, 4, 4);
        } else if constexpr (std::is_signed_v<T>) {
            const int32_t w = x;
            put(&w, 4, 4);
        } else {
            const uint32_t w = x;
            put(&w, 4, 4);
        }
    }
    void string(const String& s) {
        mark(&s);
        count(s.size());
        put(s.data(), s.size(), 1);
        align8();
    }
    template <class E>
    void array(const Array<E>& a) {
        mark(&a);
        count(a.size());
        if constexpr (CacheBlob<E>::word != 0) {
            put(a.data(), a.size() * sizeof(E), CacheBlob<E>::word);
            align8();
        } else {
            for (const E& e : a) (*this)(const_cast<E&>(e));
        }
    }

private:
    void count(size_t n) { scalar(static_cast<uint64_t>(n)); }
    void mark(const void* member) noexcept {
        if (member != watch_) return;
        align8();
        watched_at_ = pos_;
    }
    void align8() {
        static const unsigned char zeros[8] = {};
        if (pos_ % 8) put(zeros, 8 - pos_ % 8, 1);
    }
    void put(const void* p, size_t n, size_t word) {
        if (out_ && n) {
            std::memcpy(out_ + pos_, p, n);
            swapWords(out_ + pos_, n, word);
        }
        pos_ += n;
    }
    unsigned char* out_;
    size_t pos_ = 0;
    const void* watch_ = nullptr;
    size_t watched_at_ = SIZE_MAX;
};

// Bytes a struct takes at least (padding aside): what a default-made one encodes to.
class CacheMinSize : public CacheArchive<CacheMinSize> {
public:
    size_t bytes = 0;
    template <class T>
    void scalar(const T&) {
        bytes += scalarBytes<T>();
    }
    void string(const String&) { bytes += 8; }
    template <class E>
    void array(const Array<E>&) {
        bytes += 8;
    }
};

template <class T>
size_t cacheMinBytes() {
    static const size_t bytes = [] {
        T value;
        CacheMinSize m;
        m(value);
        return m.bytes;
    }();
    return bytes;
}

// A hash of the layout the visitor walks (each scalar's kind and width, each array's element
// layout), so a build whose fields differ from the file's refuses it (VersionMismatch).
class CacheSchema : public CacheArchive<CacheSchema> {
public:
    uint64_t hash = 0x6D6C6F64ull;
    template <class T>
    void scalar(const T&) {
        mix(std::is_floating_point_v<T> ? 'f' : std::is_signed_v<T> ? 'i' : 'u', scalarBytes<T>());
    }
    void string(const String&) { mix('s', 1); }
    template <class E>
    void array(const Array<E>&) {
        if constexpr (CacheBlob<E>::word != 0) {
            mix('b', sizeof(E) * 16 + CacheBlob<E>::word);
        } else {
            mix('[', 0);
            E element;
            (*this)(element);
            mix(']', 0);
        }
    }

private:
    void mix(char kind, uint64_t size) noexcept {
        const uint64_t words[3] = {hash, static_cast<uint64_t>(kind), size};
        hash = hash64(words, sizeof words);
    }
};

// Reads the encoding from untrusted bytes: every read bounds-checked, every count bounded by
// the bytes left, padding must be zero, narrowed values must fit. The first problem stops
// the reading and is kept (result(), message()).
class CacheReader : public CacheArchive<CacheReader> {
public:
    CacheReader(const unsigned char* data, size_t size) noexcept : data_(data), size_(size) {}
    bool failed() const noexcept { return result_ != Result::Ok; }
    Result result() const noexcept { return result_; }
    const char* message() const noexcept { return message_; }
    size_t position() const noexcept { return pos_; }

    template <class T>
    void scalar(T& x) {
        if (failed()) return;
        if constexpr (std::is_enum_v<T>) {
            std::underlying_type_t<T> u{};
            scalar(u);
            x = static_cast<T>(u);
        } else if constexpr (std::is_same_v<T, bool>) {
            uint32_t w = 0;
            scalar(w);
            if (!failed() && w > 1) return refuse(Result::InvalidData, "a bool of value %u", w);
            x = w != 0;
        } else if constexpr (kWideScalar<T>) {
            if (!align8()) return;
            uint64_t w = 0;
            if (!get(&w, 8, 8)) return;
            if constexpr (std::is_floating_point_v<T>) {
                std::memcpy(&x, &w, 8);
            } else {
                if (w > static_cast<uint64_t>(std::numeric_limits<T>::max()))
                    return refuse(Result::InvalidData, "a size past this host's");
                x = static_cast<T>(w);
            }
        } else if constexpr (sizeof(T) == 4) {
            get(&x, 4, 4);
        } else {
            using Wide = std::conditional_t<std::is_signed_v<T>, int32_t, uint32_t>;
            Wide w = 0;
            if (!get(&w, 4, 4)) return;
            if (w < static_cast<Wide>(std::numeric_limits<T>::min()) || w > static_cast<Wide>(std::numeric_limits<T>::max()))
                return refuse(Result::InvalidData, "value %lld does not fit in %zu bytes", static_cast<long long>(w),
                              sizeof(T));
            x = static_cast<T>(w);
        }
    }
    void string(String& s) {
        size_t n = 0;
        if (!count(n, 1)) return;
        s.assign(reinterpret_cast<const char*>(data_ + pos_), n);
        pos_ += n;
        align8();
    }
    template <class E>
    void array(Array<E>& a) {
        a.clear();
        if constexpr (CacheBlob<E>::word != 0) {
            size_t n = 0;
            if (!count(n, sizeof(E))) return;
            a.resize(n);
            if (n) get(a.data(), n * sizeof(E), CacheBlob<E>::word);
            align8();
        } else {
            size_t n = 0;
            if (!count(n, cacheMinBytes<E>())) return;
            a.reserve(n);
            MemoryResource* r = a.get_allocator().resource();
            for (size_t i = 0; i < n && !failed(); ++i) {
                // pmr-aware elements (strings) get the resource from the vector; ours take it.
                if constexpr (!std::uses_allocator_v<E, std::pmr::polymorphic_allocator<E>> &&
                              std::is_constructible_v<E, MemoryResource*>)
                    a.emplace_back(r);
                else
                    a.emplace_back();
                (*this)(a.back());
            }
        }
    }

private:
    // An element count whose elements (at least `element_bytes` each) fit in the bytes left.
    bool count(size_t& out, size_t element_bytes) {
        uint64_t n = 0;
        scalar(n);
        if (failed()) return false;
        const size_t left = size_ - pos_;
        if (n > left / (element_bytes ? element_bytes : 1)) {
            refuse(Result::InvalidFormat, "a count of %llu elements of %zu bytes with only %zu bytes left",
                   static_cast<unsigned long long>(n), element_bytes, left);
            return false;
        }
        out = static_cast<size_t>(n);
        return true;
    }
    bool align8() {
        while (!failed() && pos_ % 8) {
            if (pos_ >= size_) return refuse(Result::InvalidFormat, "truncated"), false;
            if (data_[pos_] != 0) return refuse(Result::InvalidFormat, "non-zero padding"), false;
            ++pos_;
        }
        return !failed();
    }
    bool get(void* p, size_t n, size_t word) {
        if (failed()) return false;
        if (n > size_ - pos_) {
            refuse(Result::InvalidFormat, "truncated: %zu bytes needed, %zu left", n, size_ - pos_);
            return false;
        }
        std::memcpy(p, data_ + pos_, n);
        swapWords(static_cast<unsigned char*>(p), n, word);
        pos_ += n;
        return true;
    }
    template <class... Args>
    void refuse(Result code, const char* format, Args... args) noexcept {
        if (failed()) return;
        result_ = code;
        char what[160];
        std::snprintf(what, sizeof what, format, args...);
        std::snprintf(message_, sizeof message_, "%s at payload byte %zu", what, pos_);
    }
    void refuse(Result code, const char* what) noexcept { refuse(code, "%s", what); }

    const unsigned char* data_;
    size_t size_;
    size_t pos_ = 0;
    Result result_ = Result::Ok;
    char message_[224] = {};
};

}  // namespace mlod
