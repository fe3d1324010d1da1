// The skinning kernels: every ISA this machine runs and core skinMesh agree within the
// bound docs/skinning.md states, the joint merge equals skinning with a merged palette,
// runs are bit-identical, subsets and strides write exactly their fields, and a forced
// ISA the CPU lacks is refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

#include "simd/test_skinning_support.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

namespace {

struct Slot {
    uint32_t joint;
    float weight;
};

// The documented influence rule, written independently of the stream: positive weights,
// largest first (ties: lower joint), the K largest renormalized when some are dropped,
// a single influence weight 1.
SkinnedMesh truncatedMesh(const SkinnedMesh& mesh, uint32_t k) {
    SkinnedMesh out = mesh;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        std::vector<Slot> slots;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const size_t i = static_cast<size_t>(v) * kMaxInfluences + s;
            if (mesh.weights[i] > 0.0f) slots.push_back(Slot{mesh.joints[i], mesh.weights[i]});
        }
        std::sort(slots.begin(), slots.end(), [](const Slot& a, const Slot& b) {
            return a.weight != b.weight ? a.weight > b.weight : a.joint < b.joint;
        });
        if (slots.size() > k) {
            slots.resize(k);
            float sum = 0.0f;
            for (const Slot& s : slots) sum += s.weight;
            for (Slot& s : slots) s.weight /= sum;
        }
        if (slots.size() == 1) slots[0].weight = 1.0f;  // rigid
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const size_t i = static_cast<size_t>(v) * kMaxInfluences + s;
            out.joints[i] = s < slots.size() ? static_cast<uint16_t>(slots[s].joint) : 0;
            out.weights[i] = s < slots.size() ? slots[s].weight : 0.0f;
        }
    }
    return out;
}

test::SkinnedResult reference(const SkinnedMesh& mesh, const std::vector<Mat4>& palette) {
    test::SkinnedResult r;
    r.positions.resize(mesh.vertexCount());
    r.normals.resize(mesh.hasNormals() ? mesh.vertexCount() : 0);
    skinMesh(mesh, palette.data(), r.positions.data(), mesh.hasNormals() ? r.normals.data() : nullptr);
    return r;
}

bool bitEqual(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}

}  // namespace

// The blended normal of every vertex (mat3 of the blended matrix times the bind normal).
std::vector<Vec3> blendedNormals(const SkinnedMesh& mesh, const std::vector<Mat4>& palette) {
    std::vector<Vec3> out(mesh.hasNormals() ? mesh.vertexCount() : 0);
    for (uint32_t v = 0; v < out.size(); ++v) {
        Mat4 m(0.0f);
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const size_t i = static_cast<size_t>(v) * kMaxInfluences + s;
            if (mesh.weights[i] > 0.0f) m += palette[mesh.joints[i]] * mesh.weights[i];
        }
        out[v] = glm::mat3(m) * mesh.normals[v];
    }
    return out;
}

TEST_CASE("skinning: every ISA and skinMesh agree within the documented bound, for K = 1..8",
          "[simd][skinning]") {
    const std::vector<Isa> isas = test::availableIsas();
    REQUIRE(isas.front() == Isa::Scalar);
    for (const std::string& name : test::skinningAssets()) {
        Asset a;
        REQUIRE(test::loadSkinningAsset(name, a));
        const std::vector<Mat4> palette = test::posedPalette(a);
        for (uint32_t k = 1; k <= kMaxInfluences; ++k) {
            INFO(name << " K=" << k);
            SkinningStream stream;
            SkinningStreamOptions options;
            options.influence_limit = k;
            REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), options, name.c_str(), Logger{})));
            const SkinnedMesh truncated = truncatedMesh(a.mesh, k);
            const test::SkinnedResult expected = reference(truncated, palette);  // unit normals
            const std::vector<Vec3> expected_blended = blendedNormals(truncated, palette);
            for (Isa isa : isas) {
                INFO("isa " << isaName(isa));
                const SkinningKernels kernels = test::forcedKernels(isa);
                REQUIRE(kernels.isa == isa);
                test::SkinnedResult blended, unit;
                REQUIRE(ok(test::runSkinning(kernels, stream, palette, blended)));
                REQUIRE(ok(test::runSkinning(kernels, stream, palette, unit, SkinOutputOrder::Original, true)));
                using test::BoundKind;
                CHECK(test::boundRatio(truncated, k, palette, blended.positions, expected.positions,
                                       BoundKind::Position) <= 1.0);
                CHECK(bitEqual(blended.positions, unit.positions));
                if (!a.mesh.hasNormals()) continue;
                CHECK(test::boundRatio(truncated, k, palette, blended.normals, expected_blended,
                                       BoundKind::BlendedNormal) <= 1.0);
                CHECK(test::boundRatio(truncated, k, palette, unit.normals, expected.normals, BoundKind::UnitNormal) <=
                      1.0);
                CHECK(test::maxDistance(unit.normals, expected.normals) <= 1e-5f);
            }
        }
    }
}

TEST_CASE("skinning: blended normals are left unnormalized unless unit normals are asked for",
          "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("cesium-man/CesiumMan.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    SkinningStream stream;
    REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "CesiumMan", Logger{})));
    for (Isa isa : test::availableIsas()) {
        INFO("isa " << isaName(isa));
        test::SkinnedResult blended, unit;
        REQUIRE(ok(test::runSkinning(test::forcedKernels(isa), stream, palette, blended)));
        REQUIRE(ok(test::runSkinning(test::forcedKernels(isa), stream, palette, unit, SkinOutputOrder::Original, true)));
        float shortest = 2.0f, worst_unit = 0.0f;
        for (uint32_t v = 0; v < stream.vertexCount(); ++v) {
            shortest = std::min(shortest, glm::length(blended.normals[v]));
            worst_unit = std::max(worst_unit, std::fabs(glm::length(unit.normals[v]) - 1.0f));
        }
        CHECK(shortest < 0.999f);  // a blend between two joints shrinks the normal
        CHECK(worst_unit <= 1e-6f);
    }
}

TEST_CASE("skinning: a joint merge equals skinning with the kept joints' matrices", "[simd][skinning]") {
    for (const std::string& name : {std::string("cesium-man/CesiumMan.glb"), std::string("fox/Fox.glb"),
                                    std::string("robot-expressive/RobotExpressive.glb")}) {
        INFO(name);
        Asset a;
        REQUIRE(test::loadSkinningAsset(name, a));
        const uint32_t n = a.skeleton.jointCount();
        // Drop every odd joint that has a parent: it takes its nearest kept ancestor's matrix.
        std::vector<uint32_t> remap(n);
        for (uint32_t j = 0; j < n; ++j) {
            const int32_t p = a.skeleton.parents[j];
            remap[j] = (j % 2 == 1 && p != kNoParent) ? remap[static_cast<uint32_t>(p)] : j;
        }
        const std::vector<Mat4> palette = test::posedPalette(a);
        std::vector<Mat4> merged_palette(n);
        for (uint32_t j = 0; j < n; ++j) merged_palette[j] = palette[remap[j]];

        SkinningStreamOptions plain;
        plain.influence_limit = kMaxInfluences;
        SkinningStreamOptions merging = plain;
        merging.joint_remap = remap.data();
        merging.joint_remap_size = n;
        SkinningStream unmerged, merged;
        REQUIRE(ok(unmerged.build(a.mesh, n, plain, name.c_str(), Logger{})));
        REQUIRE(ok(merged.build(a.mesh, n, merging, name.c_str(), Logger{})));

        // The merge shrinks influence counts.
        auto influenceTotal = [](const SkinningStream& s) {
            size_t total = 0;
            for (uint32_t i = 0; i < s.spanCount(); ++i) {
                const SkinningSpan& sp = s.spans()[i];
                if (sp.influences == 1) total += sp.vertex_count;
                for (size_t w = 0; sp.influences > 1 && w < static_cast<size_t>(sp.vertex_count) * sp.influences; ++w)
                    total += s.weights()[sp.weight_offset + w] > 0.0f;  // own influences, not padding
            }
            return total;
        };
        CHECK(influenceTotal(merged) < influenceTotal(unmerged));

        for (Isa isa : test::availableIsas()) {
            INFO("isa " << isaName(isa));
            const SkinningKernels kernels = test::forcedKernels(isa);
            test::SkinnedResult via_merge, via_palette;
            // Unit normals: the merge sums weights before the blend, so compare directions.
            REQUIRE(ok(test::runSkinning(kernels, merged, palette, via_merge, SkinOutputOrder::Original, true)));
            REQUIRE(ok(test::runSkinning(kernels, unmerged, merged_palette, via_palette, SkinOutputOrder::Original, true)));
            const float tolerance = 1e-5f * test::bboxDiagonal(via_palette.positions);
            CHECK(test::maxDistance(via_merge.positions, via_palette.positions) <= tolerance);
            CHECK(test::maxDistance(via_merge.normals, via_palette.normals) <= 1e-5f);
        }
    }
}

TEST_CASE("skinning: two runs are bit-identical and grouped order is the original order remapped",
          "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("cesium-man/CesiumMan.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    SkinningStream stream;
    REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "CesiumMan", Logger{})));
    for (Isa isa : test::availableIsas()) {
        INFO("isa " << isaName(isa));
        const SkinningKernels kernels = test::forcedKernels(isa);
        test::SkinnedResult first, second, grouped;
        REQUIRE(ok(test::runSkinning(kernels, stream, palette, first)));
        REQUIRE(ok(test::runSkinning(kernels, stream, palette, second)));
        CHECK(bitEqual(first.positions, second.positions));
        CHECK(bitEqual(first.normals, second.normals));
        REQUIRE(ok(test::runSkinning(kernels, stream, palette, grouped, SkinOutputOrder::Grouped)));
        uint32_t mismatches = 0;
        for (uint32_t g = 0; g < stream.vertexCount(); ++g) {
            const uint32_t v = stream.groupedToOriginal()[g];
            mismatches += std::memcmp(&grouped.positions[g], &first.positions[v], sizeof(Vec3)) != 0;
            mismatches += std::memcmp(&grouped.normals[g], &first.normals[v], sizeof(Vec3)) != 0;
        }
        CHECK(mismatches == 0);
    }
}

TEST_CASE("skinning: influence order pads fewer slots, sorts a count by joints and writes the mesh-order stream's values, every ISA",
          "[simd][skinning]") {
    for (const char* relative : {"fox/Fox.glb", "male-base-mesh/male_base_mesh.glb", "cesium-man/CesiumMan.glb"}) {
        INFO(relative);
        Asset a;
        REQUIRE(test::loadSkinningAsset(relative, a));
        const std::vector<Mat4> palette = test::posedPalette(a);
        SkinningStream mesh_order, by_influence;
        SkinningStreamOptions options;
        REQUIRE(ok(mesh_order.build(a.mesh, a.skeleton.jointCount(), options, relative, Logger{})));
        options.influence_order = true;
        REQUIRE(ok(by_influence.build(a.mesh, a.skeleton.jointCount(), options, relative, Logger{})));
        const uint32_t n = by_influence.vertexCount();
        REQUIRE(n == mesh_order.vertexCount());
        // A permutation of the mesh vertices, counts never falling, and no padding slot
        // (weight 0) in any span, where the mesh-order stream pads.
        std::vector<uint8_t> seen(n, 0);
        for (uint32_t g = 0; g < n; ++g) {
            const uint32_t v = by_influence.groupedToOriginal()[g];
            REQUIRE(v < n);
            CHECK(seen[v] == 0);
            seen[v] = 1;
        }
        // Padding slots (weight 0 in a span's last slot): the cut may still pad a small count
        // group into the next one (cheaper than a span), but far less than in mesh order.
        auto paddedSlots = [](const SkinningStream& st, bool check_order) {
            uint32_t padded = 0, previous = 0;
            for (uint32_t i = 0; i < st.spanCount(); ++i) {
                const SkinningSpan& sp = st.spans()[i];
                if (check_order) CHECK(sp.influences >= previous);
                previous = sp.influences;
                if (sp.influences < 2) continue;
                for (uint32_t k = 0; k < sp.vertex_count; ++k)
                    padded += st.weights()[sp.weight_offset + static_cast<size_t>(k) * sp.influences + sp.influences - 1] == 0.0f;
            }
            return padded;
        };
        // Within a span, vertices of one real count (weights > 0): without normals and with at
        // most two influences sorted by their joints, largest weight first (the runs of one
        // joint tuple the kernels hold in registers); otherwise in mesh order.
        const bool by_joints = !a.mesh.hasNormals();
        uint32_t unsorted = 0, runs = 0, vertices_in_runs = 0;
        for (uint32_t i = 0; i < by_influence.spanCount(); ++i) {
            const SkinningSpan& sp = by_influence.spans()[i];
            const uint32_t c = sp.influences;
            auto realCount = [&](uint32_t k) {
                if (c == 1) return 1u;
                uint32_t r = 0;
                while (r < c && by_influence.weights()[sp.weight_offset + static_cast<size_t>(k) * c + r] > 0.0f) ++r;
                return r;
            };
            const uint16_t* j = by_influence.joints() + sp.joint_offset;
            const uint32_t* ids = by_influence.groupedToOriginal() + sp.first_vertex;
            for (uint32_t k = 1; k < sp.vertex_count; ++k) {
                const uint32_t r = realCount(k);
                if (r != realCount(k - 1)) continue;
                const bool tuples = by_joints && r <= 2;
                const bool same = std::equal(j + k * c, j + k * c + r, j + (k - 1) * c);
                const bool less = tuples ? std::lexicographical_compare(j + k * c, j + k * c + r, j + (k - 1) * c,
                                                                        j + (k - 1) * c + r)
                                         : ids[k] < ids[k - 1];
                unsorted += less || (tuples && same && ids[k] < ids[k - 1]);
                if (tuples) {
                    ++vertices_in_runs;
                    runs += !same;
                }
            }
        }
        INFO("one- and two-influence vertices sorted by joints " << vertices_in_runs << ", tuple changes " << runs);
        CHECK(unsorted == 0);
        CHECK(runs * 4 <= vertices_in_runs);  // long runs (mesh order gives Fox 1.9 vertices a run)
        if (by_joints) CHECK(vertices_in_runs > n / 2);
        const uint32_t padded = paddedSlots(by_influence, true), mesh_padded = paddedSlots(mesh_order, false);
        INFO("padded vertices " << padded << " (mesh order " << mesh_padded << ")");
        CHECK(2 * padded < mesh_padded);
        CHECK(by_influence.slotCount() < mesh_order.slotCount());
        for (Isa isa : test::availableIsas()) {
            INFO("isa " << isaName(isa));
            const SkinningKernels kernels = test::forcedKernels(isa);
            test::SkinnedResult expected, got, grouped;
            REQUIRE(ok(test::runSkinning(kernels, mesh_order, palette, expected)));
            REQUIRE(ok(test::runSkinning(kernels, by_influence, palette, got)));
            REQUIRE(ok(test::runSkinning(kernels, by_influence, palette, grouped, SkinOutputOrder::Grouped)));
            uint32_t mismatches = 0;
            for (uint32_t v = 0; v < n; ++v) {
                mismatches += !(got.positions[v] == expected.positions[v]);  // == : a weight-0 slot may flip a zero's sign
                if (a.mesh.hasNormals()) mismatches += !(got.normals[v] == expected.normals[v]);
            }
            for (uint32_t g = 0; g < n; ++g) {
                const uint32_t v = by_influence.groupedToOriginal()[g];
                mismatches += std::memcmp(&grouped.positions[g], &got.positions[v], sizeof(Vec3)) != 0;
                if (a.mesh.hasNormals()) mismatches += std::memcmp(&grouped.normals[g], &got.normals[v], sizeof(Vec3)) != 0;
            }
            CHECK(mismatches == 0);
        }
    }
}

TEST_CASE("skinning: odd vertex counts and interleaved strides touch exactly the vertex fields",
          "[simd][skinning]") {
    Asset tube;
    test::makeTube(tube, 5, 400);
    const std::vector<Mat4> palette = test::posedPalette(tube);
    const test::SkinnedResult full = reference(tube.mesh, palette);
    for (uint32_t count : {1u, 3u, 15u, 17u, 33u, tube.mesh.vertexCount()}) {
        // The first `count` vertices of the tube (every influence still valid).
        SkinnedMesh mesh = tube.mesh;
        mesh.positions.resize(count);
        mesh.normals.resize(count);
        mesh.uv0.resize(count);
        mesh.joints.resize(static_cast<size_t>(count) * kMaxInfluences);
        mesh.weights.resize(static_cast<size_t>(count) * kMaxInfluences);
        mesh.indices.clear();
        SkinningStream stream;
        SkinningStreamOptions options;
        options.influence_limit = kMaxInfluences;
        REQUIRE(ok(stream.build(mesh, tube.skeleton.jointCount(), options, "tube", Logger{})));
        for (Isa isa : test::availableIsas()) {
            INFO(count << " vertices, isa " << isaName(isa));
            // Interleaved vertex: position at float 0, a canary, normal at float 4, canaries up to 10.
            constexpr size_t kFloats = 10;
            const float canary = -12345.5f;
            std::vector<float> buffer(static_cast<size_t>(count) * kFloats + kFloats, canary);
            SkinningJob job;
            job.stream = &stream;
            job.palette = palette.data();
            job.palette_size = static_cast<uint32_t>(palette.size());
            job.output.unit_normals = true;
            job.output.positions = buffer.data();
            job.output.position_stride = kFloats * sizeof(float);
            job.output.normals = buffer.data() + 4;
            job.output.normal_stride = kFloats * sizeof(float);
            REQUIRE(ok(skinWith(test::forcedKernels(isa), job, Logger{})));
            uint32_t wrong = 0, touched = 0;
            const float tolerance = 1e-5f * test::bboxDiagonal(full.positions);
            for (size_t i = 0; i < buffer.size(); ++i) {
                const size_t v = i / kFloats, f = i % kFloats;
                const bool field = v < count && (f < 3 || (f >= 4 && f < 7));
                if (!field) {
                    touched += buffer[i] != canary;
                    continue;
                }
                const float expected = f < 3 ? full.positions[v][static_cast<int>(f)] : full.normals[v][static_cast<int>(f - 4)];
                wrong += !(std::fabs(buffer[i] - expected) <= (f < 3 ? tolerance : 1e-5f));
            }
            CHECK(wrong == 0);
            CHECK(touched == 0);
        }
    }
}

TEST_CASE("skinning: a level's subset writes its own vertices and nothing between them", "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("cesium-man/CesiumMan.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    const uint32_t nv = a.mesh.vertexCount();
    // Runs of kept vertices with gaps of every length 1..6 between them.
    std::vector<uint32_t> subset;
    std::vector<uint8_t> kept(nv, 0);
    for (uint32_t v = 0, gap = 1; v < nv; v += 7 + gap, gap = gap % 6 + 1)
        for (uint32_t i = v; i < std::min(nv, v + 7); ++i) subset.push_back(i), kept[i] = 1;
    SkinningStream full, part;
    REQUIRE(ok(full.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "CesiumMan", Logger{})));
    SkinningStreamOptions options;
    options.vertex_subset = subset.data();
    options.vertex_subset_count = static_cast<uint32_t>(subset.size());
    REQUIRE(ok(part.build(a.mesh, a.skeleton.jointCount(), options, "CesiumMan", Logger{})));
    for (Isa isa : test::availableIsas()) {
        INFO("isa " << isaName(isa));
        test::SkinnedResult all, some;
        REQUIRE(ok(test::runSkinning(test::forcedKernels(isa), full, palette, all)));
        REQUIRE(ok(test::runSkinning(test::forcedKernels(isa), part, palette, some, SkinOutputOrder::Original, false, nv)));
        uint32_t wrong = 0, touched = 0;
        for (uint32_t v = 0; v < nv; ++v) {
            if (!kept[v]) {
                touched += !std::isnan(some.positions[v].x) || !std::isnan(some.normals[v].x);
                continue;
            }
            wrong += some.positions[v] != all.positions[v] || some.normals[v] != all.normals[v];
        }
        CHECK(wrong == 0);  // the same arithmetic per vertex, whichever span it lands in (zero-weight slots add 0)
        CHECK(touched == 0);
    }
}

TEST_CASE("skinning: forced ISAs fall back downwards in selectKernels and are refused by resolveKernels",
          "[simd][skinning]") {
    CHECK(selectKernels(IsaPreference::Scalar).isa == Isa::Scalar);
    const uint32_t available = availableIsaMask();
    CHECK((available & 1u) == 1u);
    SkinningKernels best;
    REQUIRE(ok(resolveKernels(IsaPreference::Best, available, &best, Logger{})));
    CHECK(selectKernels(IsaPreference::Best).isa == best.isa);
    for (uint32_t i = 0; i < kIsaCount; ++i) {
        const Isa want = static_cast<Isa>(i);
        const SkinningKernels k = test::forcedKernels(want);
        CHECK(k.skin != nullptr);
        CHECK(static_cast<uint32_t>(k.isa) <= i);
        CHECK(isaAvailable(k.isa));
        CHECK(isaAvailable(want) == ((available >> i) & 1u));
        if (isaAvailable(want)) CHECK(k.isa == want);
    }
    // A CPU without AVX-512 (and one with SSE4.1 only), played by a reduced mask.
    const uint32_t no512 = available & ~(1u << static_cast<uint32_t>(Isa::Avx512));
    for (uint32_t mask : {no512, available & 0x3u}) {
        for (uint32_t i = 0; i < kIsaCount; ++i) {
            INFO("mask " << mask << " isa " << i);
            const IsaPreference p = static_cast<IsaPreference>(i + 1);
            SkinningKernels got{};
            test::CapturedLog log;
            const Result r = resolveKernels(p, mask, &got, log.logger());
            if ((mask >> i) & 1u) {
                CHECK(r == Result::Ok);
                CHECK(got.isa == static_cast<Isa>(i));
            } else {
                CHECK(r == Result::Unsupported);
                CHECK(got.skin == nullptr);
                CHECK(log.contains(isaName(static_cast<Isa>(i))));
                CHECK(log.contains("best available"));
            }
        }
        SkinningKernels got{};
        REQUIRE(ok(resolveKernels(IsaPreference::Best, mask, &got, Logger{})));
        CHECK(((mask >> static_cast<uint32_t>(got.isa)) & 1u) == 1u);
    }
    SkinningKernels got{};
    CHECK(resolveKernels(static_cast<IsaPreference>(9), available, &got, Logger{}) == Result::InvalidArgument);
    CHECK(std::string(isaName(Isa::Avx2)) == "avx2");
}
