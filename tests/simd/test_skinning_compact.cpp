// The compact skinning stream (SkinningStreamOptions::compact): its quantized inputs stay
// within docs/skinning.md's stated error, every ISA skins the decoded inputs within the
// kernels' bound, and the end-to-end difference to the float stream is within the
// documented first-order bound. The decode is written here again, independently.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "mlod/simd/skinning_selection.hpp"
#include "simd/test_skinning_support.hpp"

using namespace mlod;

namespace {

constexpr double kPi = 3.14159265358979323846;
// docs/skinning.md "Compact stream": the bind normal's octahedral angle error bound.
constexpr double kNormalErrorDegrees = 0.004;

Vec3 decodeNormal(uint16_t u, uint16_t v) {
    double x = std::max(-1.0, static_cast<int16_t>(u) / 32767.0), y = std::max(-1.0, static_cast<int16_t>(v) / 32767.0);
    const double z = 1.0 - std::fabs(x) - std::fabs(y);
    if (z < 0.0) {
        const double ox = x;
        x = (1.0 - std::fabs(y)) * (ox >= 0.0 ? 1.0 : -1.0);
        y = (1.0 - std::fabs(ox)) * (y >= 0.0 ? 1.0 : -1.0);
    }
    const double len = std::sqrt(x * x + y * y + z * z);
    return Vec3(static_cast<float>(x / len), static_cast<float>(y / len), static_cast<float>(z / len));
}

double angleDegrees(Vec3 a, Vec3 b) {  // atan2 in double: exact for small angles
    const glm::dvec3 x(a), y(b);
    return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y)) * 180.0 / kPi;
}

// docs/skinning.md's kernel bound, widened by the decode's own rounding: the kernels and
// this test decode the same integers but may round differently (an FMA in the AVX
// kernels' box decode, the normalization's order), up to `delta` per input coordinate,
// and 1/255 as q * (1/255) or q / 255 (one ulp of each weight).
double compactBoundRatio(const SkinnedMesh& d, const std::vector<Mat4>& palette, const std::vector<Vec3>& a,
                         const std::vector<Vec3>& b, bool normals, const float* box) {
    const double u = std::ldexp(1.0, -24), k = kDefaultInfluenceLimit + 4.0, gamma = k * u / (1.0 - k * u);
    double worst = 0.0;
    for (uint32_t v = 0; v < d.vertexCount(); ++v) {
        const Vec3 x = normals ? d.normals[v] : d.positions[v];
        double delta[3];
        for (int c = 0; c < 3; ++c)
            delta[c] = normals ? 8.0 * u : 4.0 * u * (std::fabs(box[c]) + std::fabs(x[c] - box[c]));
        for (int r = 0; r < 3; ++r) {
            double sum = 0.0, slack = 0.0;
            for (uint32_t slot = 0; slot < kMaxInfluences; ++slot) {
                const size_t i = static_cast<size_t>(v) * kMaxInfluences + slot;
                const double w = d.weights[i];
                if (!(w > 0.0)) break;
                const Mat4& m = palette[d.joints[i]];
                for (int c = 0; c < 3; ++c) {
                    sum += w * std::fabs(m[c][r] * x[c]);
                    slack += w * std::fabs(m[c][r]) * delta[c];
                }
                if (!normals) sum += w * std::fabs(m[3][r]);
            }
            const double bound = 2.0 * gamma * sum + u * sum + slack;
            const double diff = std::fabs(static_cast<double>(a[v][r]) - b[v][r]);
            if (!(diff == diff)) return INFINITY;
            worst = std::max(worst, bound > 0.0 ? diff / bound : (diff > 0.0 ? INFINITY : 0.0));
        }
    }
    return worst;
}

// The mesh as the compact stream holds it: decoded positions, normals and weights on the
// stream's kept joints (slots past C empty), so skinMesh is the compact stream's reference.
SkinnedMesh decodedMesh(const SkinnedMesh& mesh, const SkinningStream& s) {
    SkinnedMesh d = mesh;
    std::fill(d.joints.begin(), d.joints.end(), uint16_t{0});
    std::fill(d.weights.begin(), d.weights.end(), 0.0f);
    const float* box = s.decodeBox();
    for (uint32_t si = 0; si < s.spanCount(); ++si) {
        const SkinningSpan& sp = s.spans()[si];
        for (uint32_t i = 0; i < sp.vertex_count; ++i) {
            const uint32_t g = sp.first_vertex + i, v = s.groupedToOriginal()[g];
            const uint16_t* q = s.compactAttributes() + static_cast<size_t>(g) * kCompactAttributeShorts;
            for (int a = 0; a < 3; ++a) d.positions[v][a] = box[a] + static_cast<float>(q[a]) * box[3 + a];
            if (d.hasNormals()) d.normals[v] = decodeNormal(q[3], q[4]);
            // skinVertex stops at the first zero weight: padding slots and weights quantized
            // to 0 are left out.
            const size_t base = static_cast<size_t>(v) * kMaxInfluences;
            uint32_t kept = 0;
            for (uint32_t slot = 0; slot < sp.influences; ++slot) {
                const size_t o = static_cast<size_t>(i) * sp.influences + slot;
                const float w = sp.influences == 1 ? 1.0f : s.compactWeights()[sp.weight_offset + o] / 255.0f;
                if (!(w > 0.0f)) continue;
                d.joints[base + kept] = s.joints()[sp.joint_offset + o];
                d.weights[base + kept++] = w;
            }
        }
    }
    return d;
}

}  // namespace

TEST_CASE("compact stream: quantized inputs within the stated error, fewer bytes", "[simd][skinning]") {
    for (const std::string& rel : test::skinningAssets()) {
        Asset a;
        REQUIRE(test::loadSkinningAsset(rel, a));
        INFO(rel);
        SkinningStream full, compact;
        SkinningStreamOptions opt;
        REQUIRE(ok(full.build(a.mesh, a.skeleton.jointCount(), opt, rel.c_str(), Logger{})));
        opt.compact = true;
        REQUIRE(ok(compact.build(a.mesh, a.skeleton.jointCount(), opt, rel.c_str(), Logger{})));
        REQUIRE(compact.compact());
        CHECK(compact.spanCount() == full.spanCount());
        // Bytes: 10 + 2C + C per vertex instead of 24 + 2C + 4C (span table and listed outputs shared).
        const size_t shared = full.spanCount() * sizeof(SkinningSpan) + full.slotCount() * sizeof(uint16_t);
        size_t weights = 0;
        for (uint32_t si = 0; si < full.spanCount(); ++si)
            if (full.spans()[si].influences > 1) weights += static_cast<size_t>(full.spans()[si].vertex_count) * full.spans()[si].influences;
        CHECK(compact.streamBytes() == shared + full.vertexCount() * 10u + weights);
        CHECK(compact.streamBytes() < full.streamBytes());

        const float* box = compact.decodeBox();
        double worst_axis = 0.0, worst_normal = 0.0;
        uint32_t bad_weights = 0;
        for (uint32_t si = 0; si < compact.spanCount(); ++si) {
            const SkinningSpan& sp = compact.spans()[si];
            for (uint32_t i = 0; i < sp.vertex_count; ++i) {
                const uint32_t g = sp.first_vertex + i, v = compact.groupedToOriginal()[g];
                const uint16_t* q = compact.compactAttributes() + static_cast<size_t>(g) * kCompactAttributeShorts;
                for (int c = 0; c < 3; ++c) {
                    const double decoded = box[c] + static_cast<float>(q[c]) * box[3 + c];
                    const double slack = 4.0 * std::ldexp(1.0, -24) * (std::fabs(box[c]) + 65535.0 * box[3 + c]);
                    // Half a step, plus the float rounding of the decode.
                    worst_axis = std::max(worst_axis, std::fabs(decoded - a.mesh.positions[v][c]) / (0.5 * box[3 + c] + slack));
                }
                if (a.mesh.hasNormals() && glm::length(a.mesh.normals[v]) > 0.5f)
                    worst_normal = std::max(worst_normal, angleDegrees(decodeNormal(q[3], q[4]), a.mesh.normals[v]));
                if (sp.influences == 1) continue;
                const size_t o = sp.weight_offset + static_cast<size_t>(i) * sp.influences;
                uint32_t sum = 0;
                for (uint32_t slot = 0; slot < sp.influences; ++slot) {
                    sum += compact.compactWeights()[o + slot];
                    bad_weights += std::fabs(compact.compactWeights()[o + slot] / 255.0 - full.weights()[o + slot]) >= 1.0 / 255.0;
                }
                bad_weights += sum != 255;
            }
        }
        CHECK(worst_axis <= 1.0);
        CHECK(worst_normal <= kNormalErrorDegrees);
        CHECK(bad_weights == 0);
    }
}

TEST_CASE("compact stream: every ISA skins its decoded inputs within the kernels' bound, and stays near the float stream",
          "[simd][skinning]") {
    for (const std::string& rel : test::skinningAssets()) {
        Asset a;
        REQUIRE(test::loadSkinningAsset(rel, a));
        INFO(rel);
        const std::vector<Mat4> palette = test::posedPalette(a);
        SkinningStream full, compact;
        SkinningStreamOptions opt;
        REQUIRE(ok(full.build(a.mesh, a.skeleton.jointCount(), opt, rel.c_str(), Logger{})));
        opt.compact = true;
        REQUIRE(ok(compact.build(a.mesh, a.skeleton.jointCount(), opt, rel.c_str(), Logger{})));
        const SkinnedMesh decoded = decodedMesh(a.mesh, compact);
        const uint32_t n = a.mesh.vertexCount();
        std::vector<Vec3> ref_p(n), ref_n(a.mesh.hasNormals() ? n : 0);
        for (uint32_t v = 0; v < n; ++v)
            skinVertex(decoded, v, palette.data(), &ref_p[v], a.mesh.hasNormals() ? &ref_n[v] : nullptr, false);

        test::SkinnedResult floats;
        REQUIRE(ok(test::runSkinning(selectKernels(IsaPreference::Scalar), full, palette, floats)));
        // First-order bound between the two streams per vertex v (metres):
        //   sum_s |w~_s - w_s| |M_s p - M_0 p|  (weights; sum_s (w~_s - w_s) = 0)
        //   + max_s ||M_s||_F |p~ - p|            (position)
        //   + both streams' kernel bound (1e-5 of the position scale, generous).
        double worst_ratio = 0.0, worst_m = 0.0, worst_deg = 0.0;
        for (uint32_t si = 0; si < full.spanCount(); ++si) {
            const SkinningSpan& sp = full.spans()[si];
            for (uint32_t i = 0; i < sp.vertex_count; ++i) {
                const uint32_t v = full.groupedToOriginal()[sp.first_vertex + i];
                const Vec4 x(a.mesh.positions[v], 1.0f);
                const uint16_t* j = full.joints() + sp.joint_offset + static_cast<size_t>(i) * sp.influences;
                const Vec3 p0 = Vec3(palette[j[0]] * x);
                double weight_term = 0.0, norm = 0.0;
                for (uint32_t slot = 0; slot < sp.influences; ++slot) {
                    const Mat4& m = palette[j[slot]];
                    if (sp.influences > 1) {
                        const size_t o = sp.weight_offset + static_cast<size_t>(i) * sp.influences + slot;
                        const double dw = std::fabs(compact.compactWeights()[o] / 255.0 - full.weights()[o]);
                        weight_term += dw * glm::length(Vec3(m * x) - p0);
                    }
                    double f = 0.0;
                    for (int c = 0; c < 3; ++c)
                        for (int r = 0; r < 3; ++r) f += static_cast<double>(m[c][r]) * m[c][r];
                    norm = std::max(norm, std::sqrt(f));
                }
                const double scale = 1.0 + glm::length(p0);
                const double bound = weight_term + norm * glm::length(decoded.positions[v] - a.mesh.positions[v]) + 1e-5 * scale;
                const double d = glm::length(ref_p[v] - floats.positions[v]);
                worst_ratio = std::max(worst_ratio, d / bound);
                worst_m = std::max(worst_m, d);
                if (a.mesh.hasNormals() && glm::length(floats.normals[v]) > 1e-3f && glm::length(ref_n[v]) > 1e-3f)
                    worst_deg = std::max(worst_deg, angleDegrees(ref_n[v], floats.normals[v]));
            }
        }
        CHECK(worst_ratio <= 1.0);
        INFO("largest difference to the float stream: " << worst_m << " m, " << worst_deg << " degrees");
        CHECK(worst_deg < 1.0);  // docs/skinning.md: 0.035-0.24 degrees on the bundled assets

        for (Isa isa : test::availableIsas()) {
            INFO(isaName(isa));
            SkinningKernels k;
            REQUIRE(ok(resolveKernels(static_cast<IsaPreference>(static_cast<uint32_t>(isa) + 1), availableIsaMask(), &k, Logger{})));
            test::SkinnedResult out, unit;
            REQUIRE(ok(test::runSkinning(k, compact, palette, out)));
            CHECK(compactBoundRatio(decoded, palette, out.positions, ref_p, false, compact.decodeBox()) <= 1.0);
            if (!a.mesh.hasNormals()) continue;
            CHECK(compactBoundRatio(decoded, palette, out.normals, ref_n, true, compact.decodeBox()) <= 1.0);
            REQUIRE(ok(test::runSkinning(k, compact, palette, unit, SkinOutputOrder::Original, true)));
            uint32_t not_unit = 0;
            for (const Vec3& u : unit.normals) not_unit += std::fabs(glm::length(u) - 1.0f) > 1e-5f;
            CHECK(not_unit == 0);
        }
    }
}

namespace {

// Palette of the weight pass: no linear part, translation (1, 2^-(j % 13), 2^((7 j) % 11 - 5))
// for joint j. Each influence then contributes w * t exactly (a power of two times w), so a
// multiply-add rounds as a multiply and an add: every ISA, FMA or not, sums the decoded
// weights in slot order to the same bits, and the sum names which weight went to which joint.
std::vector<Mat4> translationPalette(uint32_t joints) {
    std::vector<Mat4> p(joints, Mat4(0.0f));
    for (uint32_t j = 0; j < joints; ++j)
        p[j][3] = glm::vec4(1.0f, std::ldexp(1.0f, -static_cast<int>(j % 13)),
                            std::ldexp(1.0f, static_cast<int>((7 * j) % 11) - 5), 1.0f);
    return p;
}

}  // namespace

// docs/skinning.md "Compact stream": the decode is one sequence of correctly rounded
// operations in every ISA's lanes (no FMA), so every ISA decodes the same bits. Two passes:
// - attributes: rigid vertices (influence limit 1) under identity matrices write their
//   decoded inputs exactly (1 * x + 0 * y + 0 * z + 0 is exact in any order), so the
//   outputs are the decode itself;
// - weights: up to 4 influences (the vectorized uint8 weight decode runs) under
//   translationPalette, so the outputs are the decoded weights' slot-order sums.
// Also through the gather form (every third vertex selected), which decodes one at a time.
TEST_CASE("compact stream: every ISA decodes the same bits, spans and gathers", "[simd][skinning]") {
    for (const std::string& rel : test::skinningAssets())
        for (const uint32_t limit : {1u, 4u}) {
            Asset a;
            REQUIRE(test::loadSkinningAsset(rel, a));
            INFO(rel << ", influence limit " << limit);
            SkinningStream s;
            SkinningStreamOptions opt;
            opt.compact = true;
            opt.influence_limit = limit;
            REQUIRE(ok(s.build(a.mesh, a.skeleton.jointCount(), opt, rel.c_str(), Logger{})));
            const std::vector<Mat4> palette =
                limit == 1 ? std::vector<Mat4>(a.skeleton.jointCount(), Mat4(1.0f)) : translationPalette(a.skeleton.jointCount());
            const uint32_t n = s.vertexCount();
            // The decode as documented, in float, one operation at a time.
            const float* box = s.decodeBox();
            uint32_t position_mismatch = 0, multi_influence = 0;
            test::SkinnedResult scalar;
            REQUIRE(ok(test::runSkinning(selectKernels(IsaPreference::Scalar), s, palette, scalar)));
            for (uint32_t span = 0; span < s.spanCount(); ++span) {
                const SkinningSpan& sp = s.spans()[span];
                for (uint32_t i = 0; i < sp.vertex_count; ++i) {
                    const uint32_t g = sp.first_vertex + i, v = s.groupedToOriginal()[g];
                    const uint16_t* q = s.compactAttributes() + static_cast<size_t>(g) * kCompactAttributeShorts;
                    volatile float expect[3];
                    if (limit == 1) {
                        for (int c = 0; c < 3; ++c) {
                            volatile float step = static_cast<float>(q[c]) * box[3 + c];  // no contraction into an FMA
                            expect[c] = box[c] + step;
                        }
                    } else {
                        const uint16_t* j = s.joints() + sp.joint_offset + static_cast<size_t>(i) * sp.influences;
                        const uint8_t* qw = s.compactWeights() + sp.weight_offset + static_cast<size_t>(i) * sp.influences;
                        multi_influence += sp.influences > 1;
                        for (int c = 0; c < 3; ++c) expect[c] = 0.0f;
                        for (uint32_t k = 0; k < sp.influences; ++k) {
                            const float w = sp.influences == 1 ? 1.0f : static_cast<float>(qw[k]) * (1.0f / kCompactWeightSteps);
                            for (int c = 0; c < 3; ++c) expect[c] = expect[c] + w * palette[j[k]][3][c];  // w * t exact
                        }
                    }
                    for (int c = 0; c < 3; ++c) position_mismatch += scalar.positions[v][c] != expect[c];
                }
            }
            CHECK(position_mismatch == 0);
            if (limit > 1) CHECK(multi_influence > 0);
            std::vector<uint64_t> every_third((n + 63) / 64, 0);
            for (uint32_t g = 0; g < n; g += 3) every_third[g / 64] |= uint64_t{1} << (g % 64);
            for (Isa isa : test::availableIsas()) {
                INFO(isaName(isa));
                SkinningKernels k;
                REQUIRE(ok(resolveKernels(static_cast<IsaPreference>(static_cast<uint32_t>(isa) + 1), availableIsaMask(), &k, Logger{})));
                test::SkinnedResult out;
                REQUIRE(ok(test::runSkinning(k, s, palette, out)));
                uint32_t differ = 0;
                for (uint32_t v = 0; v < n; ++v) {
                    differ += out.positions[v] != scalar.positions[v];
                    if (a.mesh.hasNormals()) differ += out.normals[v] != scalar.normals[v];
                }
                CHECK(differ == 0);
                // The gather: the selected vertices exactly as above, nothing else written.
                std::vector<Vec3> pos(n, Vec3(NAN)), nrm(a.mesh.hasNormals() ? n : 0, Vec3(NAN));
                SkinningJob job;
                job.stream = &s;
                job.palette = palette.data();
                job.palette_size = static_cast<uint32_t>(palette.size());
                job.output.positions = &pos[0][0];
                job.output.normals = nrm.empty() ? nullptr : &nrm[0][0];
                REQUIRE(ok(skinSelectedWith(k, job, every_third.data(), Logger{})));
                uint32_t gather_differ = 0, written_outside = 0;
                for (uint32_t g = 0; g < n; ++g) {
                    const uint32_t v = s.groupedToOriginal()[g];
                    if (g % 3 != 0) {
                        written_outside += !std::isnan(pos[v].x);
                        continue;
                    }
                    gather_differ += pos[v] != scalar.positions[v];
                    if (!nrm.empty()) gather_differ += nrm[v] != scalar.normals[v];
                }
                CHECK(gather_differ == 0);
                CHECK(written_outside == 0);
            }
        }
}
