#include "mlod/fidelity/surface_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): tiny, fast, and ours, so samples never depend on a
// standard library's distribution implementation.
class SplitMix64 {
public:
    explicit SplitMix64(uint64_t seed) : state_(seed) {}
    uint64_t next() noexcept {
        uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1) with 53 bits.
    double unit() noexcept { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

private:
    uint64_t state_;
};

void sampleCorners(const PosedMesh& mesh, uint32_t count, Array<Vec3>& out) {
    const uint32_t corners = 3 * mesh.triangle_count;
    for (uint32_t i = 0; i < count; ++i)
        out.push_back(mesh.positions[mesh.indices[static_cast<uint64_t>(i) * corners / count]]);
}

}  // namespace

void sampleSurface(const PosedMesh& mesh, const SamplingOptions& options, Array<Vec3>& out) {
    const uint32_t count = std::max(options.samples, 1u);
    out.clear();
    out.reserve(count);

    Array<double> cumulative(out.get_allocator().resource());
    cumulative.resize(mesh.triangle_count);
    double total = 0.0;
    for (uint32_t t = 0; t < mesh.triangle_count; ++t) {
        total += static_cast<double>(triangleArea(mesh, t));
        cumulative[t] = total;
    }
    if (!(total > 0.0)) {
        sampleCorners(mesh, count, out);
        return;
    }

    SplitMix64 rng(options.seed);
    uint32_t t = 0;  // strata increase, so the triangle search only moves forward
    for (uint32_t i = 0; i < count; ++i) {
        const double target = (static_cast<double>(i) + rng.unit()) / count * total;
        while (t + 1 < mesh.triangle_count && cumulative[t] <= target) ++t;
        const Vec3& a = mesh.positions[mesh.indices[3 * t + 0]];
        const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        // Uniform on the triangle: sqrt warp of the first coordinate (Osada et al. 2002).
        const float s = static_cast<float>(std::sqrt(rng.unit()));
        const float r = static_cast<float>(rng.unit());
        out.push_back(a * (1.0f - s) + b * (s * (1.0f - r)) + c * (s * r));
    }
}

}  // namespace mlod
