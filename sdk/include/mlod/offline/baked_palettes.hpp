// Baked palettes (docs/lod_control.md, "Baked palettes"): per clip, the full skeleton's
// skinning palette (what the pose path writes at full detail) evaluated at uniform sample
// times, stored as 3x4 affine rows per joint per sample. A re-pose from it is one lerp of two
// samples per joint (12 floats, no slerp, no hierarchy walk); its error against the exact pose
// is measured at build time at the midpoints between samples, where a matrix lerp is worst.
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/math.hpp"

namespace mlod {

// Bytes of baked palettes a character type keeps at most, over its clips
// (CharacterTypeOptions::baked_bytes_limit): 16 MiB is 600 s of a 60-joint clip at 30 Hz.
// A clip past the limit is not baked: its characters re-pose through the pose path.
constexpr uint64_t kDefaultBakedBytesLimit = uint64_t{16} << 20;
// A clip keyed faster than this is baked every k-th key (k = ceil(key rate / cap)): at 60 Hz
// a frame of a 60 fps host never falls between more than two samples, and the lerp error is
// second order in the sample spacing, so a finer bake buys little for its bytes.
constexpr float kMaxBakeRate = 60.0f;
constexpr uint32_t kBakedFloatsPerJoint = 12;  // rows 0..2 of the affine palette matrix

// Where one clip's samples are (plain words: a cache blob). Sample i sits on source key
// min(i * key_stride, key_count - 1), so the first and the last key are always samples.
struct BakedClip {
    uint32_t first_sample = 0;  // index of the clip's first sample in the type's rows
    uint32_t sample_count = 0;  // 0: not baked (over the byte limit, or baking off)
    uint32_t key_stride = 1;    // source keys per sample step
    uint32_t key_count = 0;     // the clip's source keys
    LevelError error;           // skinned displacement of the lerp against the exact pose, midpoints
};

// The sample layout of a clip of key_count keys at key_rate (one rule for the bake and the
// cache's validation): every k-th key, k = ceil(rate / kMaxBakeRate) clamped to [1, keys - 1]
// so a short clip keyed fast still has its first and last key as two samples.
uint32_t bakedKeyStride(float key_rate, uint32_t key_count) noexcept;
uint32_t bakedSampleCount(uint32_t key_count, uint32_t key_stride) noexcept;
// The source key sample i sits on (BakedClip's rule), for the bake, its error and the lookup.
uint32_t bakedSampleKey(const BakedClip& clip, uint32_t sample) noexcept;

// One sample's rows from a palette matrix (affine: the last row is 0 0 0 1), and back.
void packBakedRows(const Mat4& m, float* out12) noexcept;
// palette[j] = lerp(a[j], b[j], t) for j < joints, written as full matrices (last row 0 0 0 1).
// t = 0 writes a's rows exactly. SIMD (SSE) where the build has it, else scalar; same bits.
void lerpBakedRows(const float* a, const float* b, float t, uint32_t joints, Mat4* out) noexcept;
// The sample pair and weight of key position u (source key k sits at u = k; clamped to the
// clip's keys, as the motion sampler holds the first and last key outside them).
struct BakedSample {
    uint32_t sample = 0;  // a = rows of this sample, b = of the next (or the same at the ends)
    uint32_t next = 0;
    float t = 0.0f;
};
BakedSample locateBakedSample(const BakedClip& clip, float u) noexcept;

}  // namespace mlod
