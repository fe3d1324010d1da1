// The skinning kernels: every ISA this machine runs matches the scalar reference, the
// reference matches core skinMesh, the joint merge equals skinning with a merged
// palette, runs are bit-identical, and padding lanes never reach the output.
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
// largest first (ties: lower joint), the K largest renormalized when some are dropped.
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

TEST_CASE("skinning: every ISA matches the scalar reference, which matches skinMesh, for K = 1..8",
          "[simd][skinning]") {
    const std::vector<Isa> isas = test::availableIsas();
    REQUIRE(isas.front() == Isa::Scalar);
    const SkinningKernels scalar = selectKernels(IsaPreference::Scalar);
    REQUIRE(scalar.isa == Isa::Scalar);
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
            const test::SkinnedResult expected = reference(truncatedMesh(a.mesh, k), palette);
            const float tolerance = 1e-5f * test::bboxDiagonal(expected.positions);

            test::SkinnedResult ref;
            REQUIRE(ok(test::runSkinning(scalar, stream, palette, ref)));
            CHECK(test::maxDistance(ref.positions, expected.positions) <= tolerance);
            CHECK(test::maxDistance(ref.normals, expected.normals) <= 1e-5f);
            for (Isa isa : isas) {
                INFO("isa " << isaName(isa));
                const SkinningKernels kernels = test::forcedKernels(isa);
                REQUIRE(kernels.isa == isa);
                test::SkinnedResult got;
                REQUIRE(ok(test::runSkinning(kernels, stream, palette, got)));
                CHECK(test::maxDistance(got.positions, ref.positions) <= tolerance);
                CHECK(test::maxDistance(got.normals, ref.normals) <= 1e-5f);
            }
        }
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

        // The merge shrinks influence counts: fewer or equal lanes in the higher groups.
        auto influenceTotal = [](const SkinningStream& s) {
            size_t total = 0;
            for (uint32_t g = 0; g < s.groupCount(); ++g)
                total += static_cast<size_t>(s.groups()[g].influences) * s.groups()[g].vertex_count;
            return total;
        };
        CHECK(influenceTotal(merged) < influenceTotal(unmerged));

        for (Isa isa : test::availableIsas()) {
            INFO("isa " << isaName(isa));
            const SkinningKernels kernels = test::forcedKernels(isa);
            test::SkinnedResult via_merge, via_palette;
            REQUIRE(ok(test::runSkinning(kernels, merged, palette, via_merge)));
            REQUIRE(ok(test::runSkinning(kernels, unmerged, merged_palette, via_palette)));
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
        REQUIRE(stream.laneCount() % kSkinBlock == 0);
        for (Isa isa : test::availableIsas()) {
            INFO(count << " vertices, isa " << isaName(isa));
            // Interleaved vertex: position at float 0, a canary, normal at float 4, canaries up to 10.
            constexpr size_t kFloats = 10;
            const float canary = -12345.5f;
            std::vector<float> buffer(static_cast<size_t>(count) * kFloats + kFloats, canary);
            std::vector<float> scratch(paletteScratchFloats(stream));
            SkinningJob job;
            job.stream = &stream;
            job.palette = palette.data();
            job.palette_size = static_cast<uint32_t>(palette.size());
            job.palette_scratch = scratch.data();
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

TEST_CASE("skinning: forced ISAs fall back downwards and Best picks the widest up to AVX2", "[simd][skinning]") {
    std::vector<Isa> isas = test::availableIsas();
    isas.erase(std::remove(isas.begin(), isas.end(), Isa::Avx512), isas.end());
    CHECK(selectKernels(IsaPreference::Best).isa == isas.back());
    CHECK(selectKernels(IsaPreference::Scalar).isa == Isa::Scalar);
    for (uint32_t i = 0; i < kIsaCount; ++i) {
        const Isa want = static_cast<Isa>(i);
        const SkinningKernels k = test::forcedKernels(want);
        CHECK(k.skin != nullptr);
        CHECK(static_cast<uint32_t>(k.isa) <= i);
        CHECK(isaAvailable(k.isa));
        if (isaAvailable(want)) CHECK(k.isa == want);
    }
    CHECK(std::string(isaName(Isa::Avx2)) == "avx2");
}
