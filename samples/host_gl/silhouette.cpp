#include "silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <vector>

namespace {
constexpr int kColorThreshold = 24;  // per channel, out of 255: below it the eye does not see a change
constexpr float kFar = 1e20f;

uint32_t idAt(const Image& img, int x, int y) {
    const Rgba& p = img.at(x, y);
    return uint32_t(p.r) | uint32_t(p.g) << 8 | uint32_t(p.b) << 16;
}

// 1D squared Euclidean distance transform of f (Felzenszwalb and Huttenlocher 2012).
void edt1d(const float* f, int n, float* d, std::vector<int>& v, std::vector<float>& z) {
    int k = 0;
    v[0] = 0;
    z[0] = -kFar;
    z[1] = kFar;
    for (int q = 1; q < n; ++q) {
        float s;
        for (;;) {
            const int p = v[k];
            s = ((f[q] + float(q) * q) - (f[p] + float(p) * p)) / (2.0f * float(q - p));
            if (s <= z[k] && k > 0) --k;
            else break;
        }
        if (s <= z[k]) {  // k == 0 and the new parabola is lower everywhere
            v[0] = q;
            z[0] = -kFar;
            z[1] = kFar;
            continue;
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kFar;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < float(q)) ++k;
        const float dq = float(q - v[k]);
        d[q] = dq * dq + f[v[k]];
    }
}

// Squared distance to the nearest pixel with `inside` set, over a w x h box.
std::vector<float> distanceTo(const std::vector<uint8_t>& inside, int w, int h) {
    std::vector<float> g(size_t(w) * h);
    for (size_t i = 0; i < g.size(); ++i) g[i] = inside[i] ? 0.0f : kFar;
    const int n = std::max(w, h);
    std::vector<float> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    for (int x = 0; x < w; ++x) {
        for (int y = 0; y < h; ++y) f[y] = g[size_t(y) * w + x];
        edt1d(f.data(), h, d.data(), v, z);
        for (int y = 0; y < h; ++y) g[size_t(y) * w + x] = d[y];
    }
    for (int y = 0; y < h; ++y) {
        edt1d(&g[size_t(y) * w], w, d.data(), v, z);
        std::copy(d.begin(), d.begin() + w, g.begin() + size_t(y) * w);
    }
    return g;
}

struct Box {
    int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
    bool differs = false;
    void add(int x, int y) { x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y); }
};
}  // namespace

SilhouetteDiff compareRenders(const Image& shaded_reference, const Image& shaded_test, const Image& ids_reference,
                              const Image& ids_test) {
    SilhouetteDiff out;
    const int w = shaded_reference.width(), h = shaded_reference.height();
    size_t differing = 0, covered = 0;
    std::map<uint32_t, Box> boxes;  // per character seen in either id render
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Rgba &a = shaded_reference.at(x, y), &b = shaded_test.at(x, y);
            if (std::abs(a.r - b.r) > kColorThreshold || std::abs(a.g - b.g) > kColorThreshold ||
                std::abs(a.b - b.b) > kColorThreshold)
                ++differing;
            const uint32_t ia = idAt(ids_reference, x, y), ib = idAt(ids_test, x, y);
            if (ia) ++covered, boxes[ia].add(x, y);
            if (ib) boxes[ib].add(x, y);
            if (ia != ib) {
                if (ia) boxes[ia].differs = true;
                if (ib) boxes[ib].differs = true;
            }
        }
    out.differing_share = double(differing) / (double(w) * h);
    out.covered_share = double(covered) / (double(w) * h);

    // For each character whose pixels differ: the farthest pixel of its silhouette in one
    // render from its silhouette in the other (both directions), within its box.
    for (const auto& [id, box] : boxes) {
        if (!box.differs) continue;
        const int bw = box.x1 - box.x0 + 1, bh = box.y1 - box.y0 + 1;
        std::vector<uint8_t> in_a(size_t(bw) * bh), in_b(size_t(bw) * bh);
        bool any_a = false, any_b = false;
        for (int y = 0; y < bh; ++y)
            for (int x = 0; x < bw; ++x) {
                const size_t i = size_t(y) * bw + x;
                in_a[i] = idAt(ids_reference, box.x0 + x, box.y0 + y) == id;
                in_b[i] = idAt(ids_test, box.x0 + x, box.y0 + y) == id;
                any_a |= in_a[i] != 0, any_b |= in_b[i] != 0;
            }
        if (!any_a || !any_b) {  // visible in one render only: it moved by its whole extent
            out.max_shift = std::max(out.max_shift, std::hypot(double(bw), double(bh)));
            continue;
        }
        const std::vector<float> to_a = distanceTo(in_a, bw, bh), to_b = distanceTo(in_b, bw, bh);
        float worst = 0;
        for (size_t i = 0; i < in_a.size(); ++i) {
            if (in_a[i]) worst = std::max(worst, to_b[i]);
            if (in_b[i]) worst = std::max(worst, to_a[i]);
        }
        out.max_shift = std::max(out.max_shift, std::sqrt(double(worst)));
    }
    return out;
}

Image differenceHeatMap(const Image& a, const Image& b) {
    Image out(a.width(), a.height(), Rgba{0, 0, 0, 255});
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba &p = a.at(x, y), &q = b.at(x, y);
            const int d = std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b)});
            if (d <= kColorThreshold) continue;
            const float t = std::min(1.0f, float(d) / 160.0f);
            out.at(x, y) = Rgba{uint8_t(120 + 135 * t), uint8_t(255 * t * t), uint8_t(40 * t), 255};
        }
    return out;
}
