// Skinning a bit-selected subset of a stream (skinSelectedWith, the incremental mesh mode's
// path): on every ISA, exactly the selected vertices are written, bit-identical to skinWith
// over the whole stream, in both output orders and with interleaved strides; bad input is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "mlod/core/bits.hpp"
#include "mlod/simd/skinning_selection.hpp"
#include "simd/test_skinning_support.hpp"

using namespace mlod;

namespace {

// Runs of selected vertices of every length 1..max_run with gaps of every length 1..5 (and
// a selected first and last vertex), so spans and words are entered and left mid-run: the
// short runs are gathered, the long ones (within a word or across words) go as contiguous pieces.
std::vector<uint64_t> patternBits(uint32_t n, uint32_t max_run) {
    std::vector<uint64_t> bits(bitWords(n), 0);
    uint32_t v = 0, run = 1, gap = 1;
    while (v < n) {
        for (uint32_t i = v; i < v + run && i < n; ++i) bits[i >> 6] |= uint64_t{1} << (i & 63);
        v += run + gap;
        run = run % max_run + 1;
        gap = gap % 5 + 1;
    }
    bits[(n - 1) >> 6] |= uint64_t{1} << ((n - 1) & 63);
    return bits;
}

bool selected(const std::vector<uint64_t>& bits, uint32_t v) { return (bits[v >> 6] >> (v & 63)) & 1u; }

}  // namespace

TEST_CASE("selected skinning writes exactly the selected vertices, bit-identical to the whole stream, every ISA",
          "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("cesium-man/CesiumMan.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    const uint32_t nv = a.mesh.vertexCount();
    SkinningStream stream;
    REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "CesiumMan", Logger{})));
    REQUIRE(stream.spanCount() > 1);
    for (uint32_t max_run : {9u, 150u})
    for (Isa isa : test::availableIsas()) {
        INFO("isa " << isaName(isa) << ", runs up to " << max_run);
        const std::vector<uint64_t> bits = patternBits(nv, max_run);
        const SkinningKernels kernels = test::forcedKernels(isa);
        for (SkinOutputOrder order : {SkinOutputOrder::Original, SkinOutputOrder::Grouped}) {
            for (bool unit : {false, true}) {
                test::SkinnedResult all;
                REQUIRE(ok(test::runSkinning(kernels, stream, palette, all, order, unit)));
                // Interleaved output (24 bytes a vertex), NaN where nothing may be written.
                std::vector<float> out(6 * static_cast<size_t>(nv), NAN);
                SkinningJob job;
                job.stream = &stream;
                job.palette = palette.data();
                job.palette_size = static_cast<uint32_t>(palette.size());
                job.output.positions = out.data();
                job.output.position_stride = 6 * sizeof(float);
                job.output.normals = out.data() + 3;
                job.output.normal_stride = 6 * sizeof(float);
                job.output.order = order;
                job.output.unit_normals = unit;
                REQUIRE(ok(skinSelectedWith(kernels, job, bits.data(), Logger{})));
                uint32_t wrong = 0, touched = 0, written = 0;
                for (uint32_t i = 0; i < nv; ++i) {
                    // Grouped order writes stream index i; the whole stream's vertex i is mesh vertex i.
                    const float* p = &out[6 * static_cast<size_t>(i)];
                    if (!selected(bits, i)) {
                        for (int k = 0; k < 6; ++k) touched += !std::isnan(p[k]);
                        continue;
                    }
                    ++written;
                    const Vec3 pos(p[0], p[1], p[2]), nrm(p[3], p[4], p[5]);
                    wrong += pos != all.positions[i] || nrm != all.normals[i];
                }
                CHECK(written > nv / 3);
                CHECK(wrong == 0);
                CHECK(touched == 0);
            }
        }
    }
}

TEST_CASE("selected skinning: an empty or full selection, and bad input refused", "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("rigged-figure/RiggedFigure.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    const uint32_t nv = a.mesh.vertexCount();
    SkinningStream stream;
    REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "RiggedFigure", Logger{})));
    const SkinningKernels kernels = selectKernels();
    test::SkinnedResult all;
    REQUIRE(ok(test::runSkinning(kernels, stream, palette, all)));
    std::vector<Vec3> positions(nv, Vec3(NAN));
    SkinningJob job;
    job.stream = &stream;
    job.palette = palette.data();
    job.palette_size = static_cast<uint32_t>(palette.size());
    job.output.positions = &positions[0].x;
    std::vector<uint64_t> none(bitWords(nv), 0), every(bitWords(nv), ~uint64_t{0});
    REQUIRE(ok(skinSelectedWith(kernels, job, none.data(), Logger{})));
    for (const Vec3& p : positions) CHECK(std::isnan(p.x));
    REQUIRE(ok(skinSelectedWith(kernels, job, every.data(), Logger{})));  // bits past the count are ignored
    CHECK(positions == all.positions);

    test::CapturedLog log;
    CHECK(skinSelectedWith(kernels, job, nullptr, log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("selection is null"));
    SkinningJob bad = job;
    bad.palette_size = 0;
    CHECK(skinSelectedWith(kernels, bad, every.data(), log.logger()) == Result::InvalidArgument);
    CHECK(log.contains("palette has 0 matrices"));
    CHECK(skinSelectedWith(SkinningKernels{}, job, every.data(), log.logger()) == Result::InvalidArgument);
}

// A stream without normals may skin two vertices at once (skin_x86.hpp PairVertex,
// transform then blend): a vertex must come out with the same bits whether it is paired in a
// packed run, paired or alone in a strided or gathered one, or selected with any neighbours.
TEST_CASE("positions-only streams: paired and single vertices agree bit for bit, every ISA and path",
          "[simd][skinning]") {
    Asset a;
    REQUIRE(test::loadSkinningAsset("fox/Fox.glb", a));
    const std::vector<Mat4> palette = test::posedPalette(a);
    const uint32_t nv = a.mesh.vertexCount();
    SkinningStream stream;
    REQUIRE(ok(stream.build(a.mesh, a.skeleton.jointCount(), SkinningStreamOptions{}, "Fox", Logger{})));
    REQUIRE(!stream.hasNormals());
    REQUIRE(stream.spanCount() > 1);
    for (Isa isa : test::availableIsas()) {
        INFO("isa " << isaName(isa));
        const SkinningKernels kernels = test::forcedKernels(isa);
        test::SkinnedResult all;
        REQUIRE(ok(test::runSkinning(kernels, stream, palette, all)));
        SkinningJob job;
        job.stream = &stream;
        job.palette = palette.data();
        job.palette_size = static_cast<uint32_t>(palette.size());
        job.output.position_stride = 4 * sizeof(float);
        for (uint32_t max_run : {0u, 2u, 9u, 150u}) {  // 0: the whole stream, strided
            INFO("runs up to " << max_run);
            std::vector<float> out(4 * static_cast<size_t>(nv), NAN);
            job.output.positions = out.data();
            if (max_run == 0) REQUIRE(ok(skinWith(kernels, job, Logger{})));
            const std::vector<uint64_t> bits = max_run ? patternBits(nv, max_run) : std::vector<uint64_t>();
            if (max_run) REQUIRE(ok(skinSelectedWith(kernels, job, bits.data(), Logger{})));
            uint32_t wrong = 0, touched = 0, written = 0;
            for (uint32_t i = 0; i < nv; ++i) {
                const float* p = &out[4 * static_cast<size_t>(i)];
                touched += !std::isnan(p[3]);
                if (max_run && !selected(bits, i)) {
                    touched += !std::isnan(p[0]);
                    continue;
                }
                ++written;
                wrong += Vec3(p[0], p[1], p[2]) != all.positions[i];
            }
            CHECK(written > nv / 3);
            CHECK(wrong == 0);
            CHECK(touched == 0);
        }
    }
}
