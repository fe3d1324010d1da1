// The skinning stream layout: spans tiling the stream in mesh order with consecutive (or
// listed) outputs, padding slots of weight 0, weights that still sum to 1, the span cut's
// padding, and a clear error for every kind of bad input (stream build and skinning job).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "simd/test_skinning_support.hpp"
#include "support/generated_rigs.hpp"

using namespace mlod;

// The influence count a vertex has in the mesh after the documented rule (merge, K largest).
static uint32_t ownInfluences(const SkinnedMesh& mesh, uint32_t v, uint32_t k) {
    uint32_t c = 0;
    for (uint32_t s = 0; s < kMaxInfluences; ++s) c += mesh.weights[static_cast<size_t>(v) * kMaxInfluences + s] > 0.0f;
    return std::min(c, k);
}

TEST_CASE("skinning stream: spans cover every vertex once, in mesh order, with consecutive outputs",
          "[simd][skinning]") {
    for (const std::string& name : test::skinningAssets()) {
        Asset a;
        REQUIRE(test::loadSkinningAsset(name, a));
        const uint32_t nv = a.mesh.vertexCount();
        // Every vertex, and a subset with gaps (every vertex whose id is not 2 mod 5, listed backwards).
        std::vector<uint32_t> subset;
        for (uint32_t v = nv; v-- > 0;)
            if (v % 5 != 2) subset.push_back(v);
        for (bool use_subset : {false, true})
            for (uint32_t k : {1u, 2u, 4u, 8u}) {
                INFO(name << " K=" << k << (use_subset ? " subset" : ""));
                SkinningStream s;
                SkinningStreamOptions options;
                options.influence_limit = k;
                if (use_subset) {
                    options.vertex_subset = subset.data();
                    options.vertex_subset_count = static_cast<uint32_t>(subset.size());
                }
                REQUIRE(ok(s.build(a.mesh, a.skeleton.jointCount(), options, name.c_str(), Logger{})));
                const uint32_t n = use_subset ? static_cast<uint32_t>(subset.size()) : nv;
                REQUIRE(s.vertexCount() == n);
                CHECK(s.hasNormals() == a.mesh.hasNormals());
                // Positions only: 3 floats a vertex (no 3 zeros for normals).
                const uint32_t floats = a.mesh.hasNormals() ? 6u : 3u;
                CHECK(s.attributeFloats() == floats);
                uint32_t next = 0, bad_weights = 0, bad_outputs = 0, bad_attributes = 0, previous_output = 0;
                size_t slots = 0, weights = 0, indices = 0;
                for (uint32_t si = 0; si < s.spanCount(); ++si) {
                    const SkinningSpan& sp = s.spans()[si];
                    REQUIRE(sp.first_vertex == next);  // spans tile the stream in order
                    REQUIRE(sp.vertex_count > 0);
                    CHECK(sp.influences >= 1);
                    CHECK(sp.influences <= k);
                    CHECK(sp.joint_offset == slots);
                    CHECK(sp.weight_offset == weights);
                    if (sp.indexed) CHECK(sp.index_offset == indices);
                    for (uint32_t i = 0; i < sp.vertex_count; ++i) {
                        const uint32_t g = sp.first_vertex + i;
                        const uint32_t v = s.groupedToOriginal()[g];
                        const uint32_t out = sp.indexed ? s.outputIndices()[sp.index_offset + i] : sp.first_output + i;
                        bad_outputs += out != v || (g > 0 && v <= previous_output);  // ascending mesh ids
                        previous_output = v;
                        const float* attr = s.attributes() + static_cast<size_t>(g) * floats;
                        bad_attributes += attr[0] != a.mesh.positions[v].x || attr[1] != a.mesh.positions[v].y ||
                                          attr[2] != a.mesh.positions[v].z;
                        if (a.mesh.hasNormals()) bad_attributes += attr[5] != a.mesh.normals[v].z;
                        // Own influences first (positive, sorted, summing to 1), then zero-weight padding
                        // on the vertex's first joint; one-influence spans store no weight (it is 1).
                        const uint32_t own = ownInfluences(a.mesh, v, k);
                        bad_weights += own > sp.influences;
                        const uint16_t* j = s.joints() + sp.joint_offset + static_cast<size_t>(i) * sp.influences;
                        if (sp.influences == 1) {
                            bad_weights += j[0] >= a.skeleton.jointCount();
                            continue;
                        }
                        const float* w = s.weights() + sp.weight_offset + static_cast<size_t>(i) * sp.influences;
                        float sum = 0.0f, last = 2.0f;
                        for (uint32_t slot = 0; slot < sp.influences; ++slot) {
                            bad_weights += j[slot] >= a.skeleton.jointCount();
                            if (slot >= own) {
                                bad_weights += w[slot] != 0.0f || j[slot] != j[0];
                                continue;
                            }
                            bad_weights += !(w[slot] > 0.0f && w[slot] <= last);
                            last = w[slot];
                            sum += w[slot];
                        }
                        bad_weights += std::fabs(sum - 1.0f) > 1e-5f;
                    }
                    next += sp.vertex_count;
                    slots += static_cast<size_t>(sp.vertex_count) * sp.influences;
                    weights += sp.influences > 1 ? static_cast<size_t>(sp.vertex_count) * sp.influences : 0;
                    indices += sp.indexed ? sp.vertex_count : 0;
                }
                CHECK(next == n);
                CHECK(slots == s.slotCount());
                CHECK(bad_weights == 0);
                CHECK(bad_outputs == 0);
                CHECK(bad_attributes == 0);
                // Without gaps every span is contiguous; the byte count is what the layout says.
                if (!use_subset) CHECK(indices == 0);
                CHECK(s.streamBytes() == (static_cast<size_t>(n) * floats + kSkinAttributePadFloats) * sizeof(float) +
                                             slots * sizeof(uint16_t) + weights * sizeof(float) +
                                             indices * sizeof(uint32_t) + s.spanCount() * sizeof(SkinningSpan));
            }
    }
}

TEST_CASE("skinning stream: the span cut pads short runs instead of cutting them", "[simd][skinning]") {
    // Alternating 1- and 2-influence vertices: one span of 2 beats a span per vertex.
    Asset tube;
    test::makeTube(tube, 4, 200);
    SkinnedMesh mesh = tube.mesh;
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        float* w = &mesh.weights[static_cast<size_t>(v) * kMaxInfluences];
        uint16_t* j = &mesh.joints[static_cast<size_t>(v) * kMaxInfluences];
        for (uint32_t s = 0; s < kMaxInfluences; ++s) w[s] = 0.0f, j[s] = 0;
        j[0] = 1, w[0] = v % 2 ? 0.75f : 1.0f;
        if (v % 2) j[1] = 2, w[1] = 0.25f;
    }
    SkinningStream s;
    REQUIRE(ok(s.build(mesh, tube.skeleton.jointCount(), SkinningStreamOptions{}, "tube", Logger{})));
    CHECK(s.spanCount() == 1);
    CHECK(s.spans()[0].influences == 2);
    // Long runs of one count keep their own spans (a one-influence run skips the blend).
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
        float* w = &mesh.weights[static_cast<size_t>(v) * kMaxInfluences];
        const bool two = v >= mesh.vertexCount() / 2;
        w[0] = two ? 0.75f : 1.0f;
        w[1] = two ? 0.25f : 0.0f;
        mesh.joints[static_cast<size_t>(v) * kMaxInfluences + 1] = 2;
    }
    REQUIRE(ok(s.build(mesh, tube.skeleton.jointCount(), SkinningStreamOptions{}, "tube", Logger{})));
    REQUIRE(s.spanCount() == 2);
    CHECK(s.spans()[0].influences == 1);
    CHECK(s.spans()[1].influences == 2);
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
        CHECK(s.spanCount() == 0);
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
    std::vector<float> positions(3 * stream.vertexCount(), 7.0f), normals(3 * stream.vertexCount(), 7.0f);
    SkinningJob good;
    good.stream = &stream;
    good.palette = palette.data();
    good.palette_size = static_cast<uint32_t>(palette.size());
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
