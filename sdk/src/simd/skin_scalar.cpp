// The scalar reference kernel: one lane at a time, same stream and the same blend order
// as core/pose.hpp skinMesh (matrix accumulated from zero, influence by influence).
#include <cmath>

#include "simd/simd.hpp"

namespace mlod::simd {

namespace {

template <uint32_t C>
struct ScalarBlock {
    static void run(const KernelArgs& args, const BlockView& view) noexcept {
        const float* rows = args.rows;
        const bool normals = args.normals != nullptr;
        float soa[6 * kBlock];
        for (uint32_t lane = 0; lane < kBlock; ++lane) {
            float m[12] = {};
            for (uint32_t s = 0; s < C; ++s) {
                const float w = view.weights[s * kBlock + lane];
                const float* r = rows + static_cast<size_t>(view.joints[s * kBlock + lane]) * kRowFloats;
                for (int e = 0; e < 12; ++e) m[e] += r[e] * w;
            }
            const float* a = view.attributes;
            const float px = a[lane], py = a[kBlock + lane], pz = a[2 * kBlock + lane];
            for (int r = 0; r < 3; ++r)
                soa[r * kBlock + lane] = m[4 * r] * px + m[4 * r + 1] * py + m[4 * r + 2] * pz + m[4 * r + 3];
            if (!normals) continue;
            const float nx = a[3 * kBlock + lane], ny = a[4 * kBlock + lane], nz = a[5 * kBlock + lane];
            float n[3];
            for (int r = 0; r < 3; ++r) n[r] = m[4 * r] * nx + m[4 * r + 1] * ny + m[4 * r + 2] * nz;
            const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            const float src[3] = {nx, ny, nz};
            for (int r = 0; r < 3; ++r) soa[(3 + r) * kBlock + lane] = len > 0.0f ? n[r] / len : src[r];
        }
        storeLanes(args, view.targets, kBlock, soa);
    }
};

}  // namespace

void skinScalar(const KernelArgs& args) noexcept { forEachBlock<ScalarBlock>(args); }

}  // namespace mlod::simd
