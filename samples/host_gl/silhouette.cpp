#include "silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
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

}  // namespace

double silhouetteShift(const Image& a, const Image& b) {
    const int w = a.width(), h = a.height();
    std::vector<uint8_t> in_a(size_t(w) * h), in_b(size_t(w) * h);
    bool any_a = false, any_b = false;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            in_a[i] = (a.at(x, y).r | a.at(x, y).g | a.at(x, y).b) != 0;
            in_b[i] = (b.at(x, y).r | b.at(x, y).g | b.at(x, y).b) != 0;
            any_a |= in_a[i] != 0, any_b |= in_b[i] != 0;
        }
    if (!any_a && !any_b) return 0;
    if (!any_a || !any_b) return std::hypot(double(w), double(h));
    const std::vector<float> to_a = distanceTo(in_a, w, h), to_b = distanceTo(in_b, w, h);
    float worst = 0;
    for (size_t i = 0; i < in_a.size(); ++i) {
        if (in_a[i]) worst = std::max(worst, to_b[i]);
        if (in_b[i]) worst = std::max(worst, to_a[i]);
    }
    return std::sqrt(double(worst));
}

SilhouetteDiff compareRenders(const Image& shaded_reference, const Image& shaded_test, const Image& ids_reference) {
    SilhouetteDiff out;
    const int w = shaded_reference.width(), h = shaded_reference.height();
    size_t differing = 0, covered = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Rgba &a = shaded_reference.at(x, y), &b = shaded_test.at(x, y);
            if (std::abs(a.r - b.r) > kColorThreshold || std::abs(a.g - b.g) > kColorThreshold ||
                std::abs(a.b - b.b) > kColorThreshold)
                ++differing;
            if (idAt(ids_reference, x, y)) ++covered;
        }
    out.differing_share = double(differing) / (double(w) * h);
    out.covered_share = double(covered) / (double(w) * h);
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
