// The skinning stream layout: groups by influence count, whole padded blocks, a
// permutation covering every vertex once, weights that still sum to 1, and a clear
// error for every kind of bad input (stream build and skinning job).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "simd/test_skinning_support.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

TEST_CASE("skinning stream: groups, padding and the permutation back to mesh order", "[simd][skinning]") {
    for (const std::string& name : test::skinningAssets()) {
        Asset a;
        REQUIRE(test::loadSkinningAsset(name, a));
        for (uint32_t k : {1u, 2u, 4u, 8u}) {
            INFO(name << " K=" << k);
            SkinningStream s;
            SkinningStreamOptions options;
            options.influence_limit = k;
            REQUIRE(ok(s.build(a.mesh, a.skeleton.jointCount(), options, name.c_str(), Logger{})));
            CHECK(s.vertexCount() == a.mesh.vertexCount());
            CHECK(s.hasNormals() == a.mesh.hasNormals());
            uint32_t vertices = 0, blocks = 0, previous = 0;
            for (uint32_t gi = 0; gi < s.groupCount(); ++gi) {
                const SkinningGroup& g = s.groups()[gi];
                CHECK(g.influences > previous);  // ascending, no empty group
                CHECK(g.influences <= std::min(k, a.mesh.max_influences));
                CHECK(g.vertex_count > 0);
                CHECK(g.first_block == blocks);
                CHECK(g.block_count == (g.vertex_count + kSkinBlock - 1) / kSkinBlock);
                previous = g.influences;
                vertices += g.vertex_count;
                blocks += g.block_count;
                // Every real lane: weights positive, sorted, sum 1; padding lanes all zero.
                uint32_t bad = 0;
                for (uint32_t b = 0; b < g.block_count; ++b)
                    for (uint32_t lane = 0; lane < kSkinBlock; ++lane) {
                        const uint32_t t = s.laneTargets(SkinOutputOrder::Original)[(g.first_block + b) * kSkinBlock + lane];
                        float sum = 0.0f, last = 2.0f;
                        for (uint32_t slot = 0; slot < g.influences; ++slot) {
                            const size_t i = g.influence_offset + (static_cast<size_t>(b) * g.influences + slot) * kSkinBlock + lane;
                            const float w = s.weights()[i];
                            if (t == kSkinPaddingLane) {
                                bad += w != 0.0f;
                                continue;
                            }
                            bad += !(w > 0.0f && w <= last) || s.joints()[i] >= a.skeleton.jointCount();
                            last = w;
                            sum += w;
                        }
                        if (t != kSkinPaddingLane) bad += std::fabs(sum - 1.0f) > 1e-5f;
                    }
                CHECK(bad == 0);
            }
            CHECK(vertices == s.vertexCount());
            CHECK(blocks == s.blockCount());
            // Each mesh vertex appears in exactly one lane, with its bind position, in both orders.
            std::vector<uint32_t> seen(s.vertexCount(), 0);
            uint32_t wrong_position = 0, wrong_grouped = 0;
            for (uint32_t lane = 0; lane < s.laneCount(); ++lane) {
                const uint32_t v = s.laneTargets(SkinOutputOrder::Original)[lane];
                const uint32_t g = s.laneTargets(SkinOutputOrder::Grouped)[lane];
                if (v == kSkinPaddingLane) {
                    wrong_grouped += g != kSkinPaddingLane;
                    continue;
                }
                REQUIRE(v < s.vertexCount());
                ++seen[v];
                const float* attr = s.attributes() + (lane / kSkinBlock) * kSkinBlockAttributeFloats + lane % kSkinBlock;
                wrong_position += attr[0] != a.mesh.positions[v].x || attr[kSkinBlock] != a.mesh.positions[v].y ||
                                  attr[2 * kSkinBlock] != a.mesh.positions[v].z;
                wrong_grouped += g >= s.vertexCount() || s.groupedToOriginal()[g] != v;
            }
            CHECK(std::count(seen.begin(), seen.end(), 1u) == static_cast<long>(s.vertexCount()));
            CHECK(wrong_position == 0);
            CHECK(wrong_grouped == 0);
        }
    }
}

TEST_CASE("skinning stream: bad inputs are refused with a message and leave it empty", "[simd][skinning]") {
    Asset tube;
    test::makeTube(tube, 4, 200);
    const uint32_t n = tube.skeleton.jointCount();
    auto expectFailure = [&](const SkinnedMesh& mesh, uint32_t joints, const SkinningStreamOptions& options,
                             const char* needle) {
        test::CapturedLog log;
        SkinningStream s;
        REQUIRE(ok(s.build(tube.mesh, n, SkinningStreamOptions{}, "tube", Logger{})));  // a previous build is cleared
        CHECK(s.build(mesh, joints, options, "tube.glb", log.logger()) == Result::InvalidArgument);
        CHECK(s.vertexCount() == 0);
        CHECK(s.laneCount() == 0);
        INFO(log.joined());
        CHECK(log.contains("tube.glb"));
        CHECK(log.contains(needle));
    };
    SkinningStreamOptions options;
    options.influence_limit = 0;
    expectFailure(tube.mesh, n, options, "influence limit 0");
    options.influence_limit = 9;
    expectFailure(tube.mesh, n, options, "influence limit 9");
    expectFailure(tube.mesh, 0, SkinningStreamOptions{}, "joint count 0");
    expectFailure(SkinnedMesh{}, n, SkinningStreamOptions{}, "no vertices");

    SkinnedMesh bad_joint = tube.mesh;
    bad_joint.joints[5 * kMaxInfluences] = static_cast<uint16_t>(n);
    expectFailure(bad_joint, n, SkinningStreamOptions{}, "vertex 5 uses joint");
    SkinnedMesh nan_weight = tube.mesh;
    nan_weight.weights[7 * kMaxInfluences + 1] = NAN;
    expectFailure(nan_weight, n, SkinningStreamOptions{}, "vertex 7 has weight");
    SkinnedMesh no_influence = tube.mesh;
    for (uint32_t s = 0; s < kMaxInfluences; ++s) no_influence.weights[3 * kMaxInfluences + s] = 0.0f;
    expectFailure(no_influence, n, SkinningStreamOptions{}, "vertex 3 has no influence");
    SkinnedMesh short_weights = tube.mesh;
    short_weights.weights.pop_back();
    expectFailure(short_weights, n, SkinningStreamOptions{}, "influence arrays");

    std::vector<uint32_t> remap(n);
    for (uint32_t j = 0; j < n; ++j) remap[j] = j;
    SkinningStreamOptions remapped;
    remapped.joint_remap = remap.data();
    remapped.joint_remap_size = n - 1;
    expectFailure(tube.mesh, n, remapped, "joint remap has");
    remap[2] = n;
    remapped.joint_remap_size = n;
    expectFailure(tube.mesh, n, remapped, "joint remap sends joint 2");
}

TEST_CASE("skinning job: bad arguments are refused with a message and write nothing", "[simd][skinning]") {
    Asset tube;
    test::makeTube(tube, 4, 200);
    SkinningStream stream;
    REQUIRE(ok(stream.build(tube.mesh, tube.skeleton.jointCount(), SkinningStreamOptions{}, "tube", Logger{})));
    const std::vector<Mat4> palette = test::posedPalette(tube);
    std::vector<float> scratch(paletteScratchFloats(stream));
    std::vector<float> positions(3 * stream.vertexCount(), 7.0f), normals(3 * stream.vertexCount(), 7.0f);
    SkinningJob good;
    good.stream = &stream;
    good.palette = palette.data();
    good.palette_size = static_cast<uint32_t>(palette.size());
    good.palette_scratch = scratch.data();
    good.output.positions = positions.data();
    good.output.normals = normals.data();
    const SkinningKernels kernels = selectKernels();

    auto expectFailure = [&](const SkinningJob& job, const char* needle) {
        test::CapturedLog log;
        CHECK(skinWith(kernels, job, log.logger()) == Result::InvalidArgument);
        INFO(log.joined());
        CHECK(log.contains(needle));
        CHECK(std::count(positions.begin(), positions.end(), 7.0f) == static_cast<long>(positions.size()));
    };
    SkinningJob j = good;
    j.stream = nullptr;
    expectFailure(j, "stream is null");
    SkinningStream empty;
    j = good;
    j.stream = &empty;
    expectFailure(j, "stream is empty");
    j = good;
    j.palette = nullptr;
    expectFailure(j, "palette is null");
    j = good;
    j.palette_size = stream.jointCount() - 1;
    expectFailure(j, "palette has");
    j = good;
    j.palette_scratch = nullptr;
    expectFailure(j, "scratch is null");
    j = good;
    j.output.positions = nullptr;
    expectFailure(j, "positions are null");
    j = good;
    j.output.position_stride = 8;
    expectFailure(j, "position stride 8");
    j = good;
    j.output.normal_stride = 14;
    expectFailure(j, "normal stride 14");
    j = good;
    j.output.order = static_cast<SkinOutputOrder>(5);
    expectFailure(j, "output order 5");
    {
        test::CapturedLog log;
        CHECK(skinWith(SkinningKernels{Isa::Scalar, nullptr}, good, log.logger()) == Result::InvalidArgument);
        CHECK(log.contains("kernel table is empty"));
    }
    // Normals requested from a mesh without normals.
    SkinnedMesh bare = tube.mesh;
    bare.normals.clear();
    SkinningStream bare_stream;
    REQUIRE(ok(bare_stream.build(bare, tube.skeleton.jointCount(), SkinningStreamOptions{}, "tube", Logger{})));
    CHECK_FALSE(bare_stream.hasNormals());
    j = good;
    j.stream = &bare_stream;
    expectFailure(j, "mesh has none");
    j.output.normals = nullptr;
    CHECK(ok(skinWith(kernels, j, Logger{})));  // positions only is fine
    CHECK(std::count(positions.begin(), positions.end(), 7.0f) == 0);
    CHECK(ok(skinWith(kernels, good, Logger{})));
}
