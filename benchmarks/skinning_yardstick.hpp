// The yardstick for the skinning kernels (issue 13): the scalar kernel and stream layout
// as they stood at commit b02338a, frozen here unchanged so every run measures the
// current kernels against the same baseline in the same process. Layout: vertices grouped
// by influence count, AoSoA blocks of 16 lanes (px py pz nx ny nz x 16, then per
// influence 16 uint16 joints and 16 float weights), a uint32 output index per lane; the
// palette converted per call to 3x4 rows in 64-byte entries; normals always renormalized.
// Benchmark-only code: nothing in the SDK uses it.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mlod/core/model.hpp"

namespace mlod::bench {

class YardstickSkinning {
public:
    static constexpr uint32_t kBlock = 16, kRowFloats = 16, kPadding = 0xFFFFFFFFu;

    // K = 4 influences, every vertex, original order (the benchmarks' case).
    explicit YardstickSkinning(const SkinnedMesh& mesh) {
        const uint32_t n = mesh.vertexCount(), k = 4;
        std::vector<Influence> kept(static_cast<size_t>(n) * kMaxInfluences);
        std::vector<uint8_t> counts(n);
        uint32_t per_count[kMaxInfluences + 1] = {};
        for (uint32_t v = 0; v < n; ++v) {
            counts[v] = static_cast<uint8_t>(keptInfluences(mesh, v, k, &kept[static_cast<size_t>(v) * kMaxInfluences]));
            ++per_count[counts[v]];
        }
        uint32_t blocks = 0;
        size_t influence_elements = 0;
        for (uint32_t c = 1; c <= k; ++c) {
            if (per_count[c] == 0) continue;
            Group g;
            g.influences = c;
            g.first_block = blocks;
            g.block_count = (per_count[c] + kBlock - 1) / kBlock;
            g.influence_offset = influence_elements;
            groups_.push_back(g);
            blocks += g.block_count;
            influence_elements += static_cast<size_t>(g.block_count) * c * kBlock;
        }
        attributes_.assign(static_cast<size_t>(blocks) * 6 * kBlock, 0.0f);
        joints_.assign(influence_elements, 0);
        weights_.assign(influence_elements, 0.0f);
        targets_.assign(static_cast<size_t>(blocks) * kBlock, kPadding);
        has_normals_ = mesh.hasNormals();
        for (const Group& g : groups_) {
            uint32_t lane_in_group = 0;
            for (uint32_t v = 0; v < n; ++v) {
                if (counts[v] != g.influences) continue;
                const uint32_t block = g.first_block + lane_in_group / kBlock, lane = lane_in_group % kBlock;
                float* attr = &attributes_[static_cast<size_t>(block) * 6 * kBlock];
                for (int a = 0; a < 3; ++a) {
                    attr[a * kBlock + lane] = mesh.positions[v][a];
                    if (has_normals_) attr[(3 + a) * kBlock + lane] = mesh.normals[v][a];
                }
                const size_t infl = g.influence_offset + static_cast<size_t>(lane_in_group / kBlock) * g.influences * kBlock;
                const Influence* in = &kept[static_cast<size_t>(v) * kMaxInfluences];
                for (uint32_t s = 0; s < g.influences; ++s) {
                    joints_[infl + s * kBlock + lane] = static_cast<uint16_t>(in[s].joint);
                    weights_[infl + s * kBlock + lane] = in[s].weight;
                }
                targets_[static_cast<size_t>(block) * kBlock + lane] = v;
                ++lane_in_group;
            }
        }
        rows_.assign(static_cast<size_t>(jointCount(mesh)) * kRowFloats, 0.0f);
    }

    // Bytes read per call (stream + lane indices) as the old streamBytes() counted them.
    size_t streamBytes() const {
        return attributes_.size() * sizeof(float) + joints_.size() * sizeof(uint16_t) + weights_.size() * sizeof(float) +
               targets_.size() * sizeof(uint32_t);
    }

    // Positions and unit normals, packed xyz, original order.
    void skin(const Mat4* palette, float* positions, float* normals) {
        const uint32_t joints = static_cast<uint32_t>(rows_.size() / kRowFloats);
        for (uint32_t j = 0; j < joints; ++j) {
            const Mat4& m = palette[j];
            float* row = &rows_[static_cast<size_t>(j) * kRowFloats];
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c) row[r * 4 + c] = m[c][r];
            row[12] = row[13] = row[14] = row[15] = 0.0f;
        }
        for (const Group& g : groups_)
            for (uint32_t b = 0; b < g.block_count; ++b) {
                const size_t infl = static_cast<size_t>(b) * g.influences * kBlock;
                const float* attributes = &attributes_[static_cast<size_t>(g.first_block + b) * 6 * kBlock];
                const uint16_t* jv = &joints_[g.influence_offset + infl];
                const float* wv = &weights_[g.influence_offset + infl];
                const uint32_t* targets = &targets_[static_cast<size_t>(g.first_block + b) * kBlock];
                switch (g.influences) {
                    case 1: block<1>(attributes, jv, wv, targets, positions, normals); break;
                    case 2: block<2>(attributes, jv, wv, targets, positions, normals); break;
                    case 3: block<3>(attributes, jv, wv, targets, positions, normals); break;
                    case 4: block<4>(attributes, jv, wv, targets, positions, normals); break;
                    default: break;
                }
            }
    }

private:
    struct Influence {
        uint32_t joint;
        float weight;
    };
    struct Group {
        uint32_t influences = 0, first_block = 0, block_count = 0;
        size_t influence_offset = 0;
    };

    static uint32_t jointCount(const SkinnedMesh& mesh) {
        uint32_t n = 0;
        for (uint16_t j : mesh.joints) n = std::max<uint32_t>(n, j + 1u);
        return n;
    }

    static uint32_t keptInfluences(const SkinnedMesh& mesh, uint32_t v, uint32_t k, Influence* out) {
        uint32_t count = 0;
        const size_t base = static_cast<size_t>(v) * kMaxInfluences;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = mesh.weights[base + s];
            if (!(w > 0.0f)) continue;
            const uint32_t j = mesh.joints[base + s];
            uint32_t i = 0;
            while (i < count && out[i].joint != j) ++i;
            if (i == count) out[count++] = Influence{j, w};
            else out[i].weight += w;
        }
        std::sort(out, out + count, [](const Influence& a, const Influence& b) {
            return a.weight != b.weight ? a.weight > b.weight : a.joint < b.joint;
        });
        if (count > k) {
            count = k;
            float sum = 0.0f;
            for (uint32_t i = 0; i < count; ++i) sum += out[i].weight;
            for (uint32_t i = 0; i < count; ++i) out[i].weight /= sum;
        }
        return count;
    }

    // The frozen ScalarBlock<C>::run and storeLanes (packed stride 12).
    template <uint32_t C>
    void block(const float* a, const uint16_t* joints, const float* weights, const uint32_t* targets, float* positions,
               float* normals) const {
        const float* rows = rows_.data();
        float soa[6 * kBlock];
        for (uint32_t lane = 0; lane < kBlock; ++lane) {
            float m[12] = {};
            for (uint32_t s = 0; s < C; ++s) {
                const float w = weights[s * kBlock + lane];
                const float* r = rows + static_cast<size_t>(joints[s * kBlock + lane]) * kRowFloats;
                for (int e = 0; e < 12; ++e) m[e] += r[e] * w;
            }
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
        for (uint32_t i = 0; i < kBlock; ++i) {
            const uint32_t t = targets[i];
            if (t == kPadding) continue;
            float* p = positions + 3 * static_cast<size_t>(t);
            p[0] = soa[i];
            p[1] = soa[kBlock + i];
            p[2] = soa[2 * kBlock + i];
            if (normals) {
                float* nn = normals + 3 * static_cast<size_t>(t);
                nn[0] = soa[3 * kBlock + i];
                nn[1] = soa[4 * kBlock + i];
                nn[2] = soa[5 * kBlock + i];
            }
        }
    }

    std::vector<Group> groups_;
    std::vector<float> attributes_, weights_, rows_;
    std::vector<uint16_t> joints_;
    std::vector<uint32_t> targets_;
    bool has_normals_ = false;
};

}  // namespace mlod::bench
