// KHR_mesh_quantization as gltfpack writes it (tests/data/quantized, see its README):
// loaded next to the unquantized source, the rest pose, the bind shape, the inverse binds,
// normals and uv0 agree within the quantization grids.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "mlod/core/pose.hpp"
#include "mlod/io/import.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

std::vector<Vec3> restSkinned(const Asset& a) {
    const uint32_t n = a.skeleton.jointCount();
    std::vector<Mat4> model(n), palette(n);
    localToModel(a.skeleton, a.skeleton.bind_local.data(), model.data());
    skinningPalette(a.skeleton, model.data(), palette.data());
    std::vector<Vec3> out(a.mesh.vertexCount());
    skinMesh(a.mesh, palette.data(), out.data(), nullptr);
    return out;
}

float extent(const std::vector<Vec3>& points) {
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Vec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const Vec3 e = hi - lo;
    return std::max(e.x, std::max(e.y, e.z));
}

void load(const std::string& path, Asset& out, test::CapturedLog& log) {
    const Result r = importGltf(path.c_str(), {}, log.logger(), out);
    INFO(path << "\n" << log.joined());
    REQUIRE(r == Result::Ok);
}

// Worst distance from a quantized vertex to the nearest source vertex.
float worstNearest(const std::vector<Vec3>& quantized, const std::vector<Vec3>& source) {
    float worst = 0.0f;
    for (const Vec3& q : quantized) {
        float best = INFINITY;
        for (const Vec3& s : source) best = std::min(best, glm::length(q - s));
        worst = std::max(worst, best);
    }
    return worst;
}

int32_t jointNamed(const Skeleton& s, const String& name) {
    for (uint32_t j = 0; j < s.jointCount(); ++j)
        if (s.names[j] == name) return static_cast<int32_t>(j);
    return -1;
}

struct Pair {
    const char* source;
    const char* quantized;
};

}  // namespace

TEST_CASE("gltfpack-quantized files: rest pose, bind shape and inverse binds match the unquantized source",
          "[io]") {
    const Pair pairs[] = {{"fox/Fox.glb", "quantized/Fox.gltfpack.glb"},
                          {"rigged-simple/RiggedSimple.glb", "quantized/RiggedSimple.gltfpack.glb"}};
    for (const Pair& pair : pairs) {
        INFO(pair.quantized);
        test::CapturedLog log;
        Asset source, quantized;
        load(test::assetPath(pair.source), source, log);
        load(test::dataPath(pair.quantized), quantized, log);
        CHECK(log.contains("quantized positions"));
        REQUIRE(quantized.mesh.triangleCount() == source.mesh.triangleCount());
        REQUIRE(quantized.skeleton.jointCount() == source.skeleton.jointCount());

        // 14-bit positions: half a grid step per axis; allow two steps of the largest extent.
        const std::vector<Vec3> source_rest = restSkinned(source);
        const float step = extent(source_rest) / 16383.0f;
        CHECK(worstNearest(restSkinned(quantized), source_rest) <= 2.0f * step);
        // The dequantization left the inverse binds: the stored bind shape is the source's.
        const std::vector<Vec3> source_bind(source.mesh.positions.begin(), source.mesh.positions.end());
        const std::vector<Vec3> quantized_bind(quantized.mesh.positions.begin(), quantized.mesh.positions.end());
        CHECK(worstNearest(quantized_bind, source_bind) <= 2.0f * extent(source_bind) / 16383.0f);
        CHECK(extent(quantized_bind) == Approx(extent(source_bind)).epsilon(1e-3));
        for (uint32_t j = 0; j < source.skeleton.jointCount(); ++j) {
            const int32_t k = jointNamed(quantized.skeleton, source.skeleton.names[j]);
            INFO("joint " << source.skeleton.names[j]);
            REQUIRE(k >= 0);
            const Mat4& a = source.skeleton.inverse_bind[j];
            const Mat4& b = quantized.skeleton.inverse_bind[static_cast<size_t>(k)];
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 3; ++r) CHECK(b[c][r] == Approx(a[c][r]).margin(1e-4 * (1.0 + std::fabs(a[c][r]))));
        }

        // Per vertex: a source vertex at the same place with the same normal and uv0.
        REQUIRE(quantized.mesh.hasNormals() == source.mesh.hasNormals());
        REQUIRE(quantized.mesh.hasUv0() == source.mesh.hasUv0());
        float worst_normal_dot = 1.0f, worst_uv = 0.0f;
        for (uint32_t v = 0; v < quantized.mesh.vertexCount(); ++v) {
            float best_dot = -1.0f, best_uv = INFINITY;
            for (uint32_t s = 0; s < source.mesh.vertexCount(); ++s) {
                if (glm::length(quantized_bind[v] - source_bind[s]) > 2.0f * step) continue;
                if (source.mesh.hasNormals())
                    best_dot = std::max(best_dot, glm::dot(quantized.mesh.normals[v], source.mesh.normals[s]));
                if (source.mesh.hasUv0())
                    best_uv = std::min(best_uv, glm::length(quantized.mesh.uv0[v] - source.mesh.uv0[s]));
            }
            if (source.mesh.hasNormals()) worst_normal_dot = std::min(worst_normal_dot, best_dot);
            if (source.mesh.hasUv0()) worst_uv = std::max(worst_uv, best_uv);
        }
        // 8-bit normals (about half a degree per step); 12-bit uv over a range of at most 1.
        if (source.mesh.hasNormals()) CHECK(worst_normal_dot >= 0.999f);
        if (source.mesh.hasUv0()) CHECK(worst_uv <= 2.0f / 4095.0f);
    }
}

TEST_CASE("gltfpack-quantized Fox: uv0 comes out of KHR_texture_transform, not the raw grid", "[io]") {
    test::CapturedLog log;
    Asset quantized;
    load(test::dataPath("quantized/Fox.gltfpack.glb"), quantized, log);
    REQUIRE(quantized.mesh.hasUv0());
    // Raw normalized 12-bit values span [0, 4095/65535]; the transform scales them by ~15.4.
    float hi = 0.0f;
    for (const Vec2& uv : quantized.mesh.uv0) hi = std::max(hi, std::max(uv.x, uv.y));
    CHECK(hi > 0.5f);
    CHECK(hi <= 1.0f);
}
