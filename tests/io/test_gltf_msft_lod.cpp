// MSFT_lod on import: a file baked by mlod (one mesh per level, the coarser level nodes in
// the top node's MSFT_lod ids) loads level 0 by default; only_mesh picks any one level.
#include <cstdio>
#include <string>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "export/lod_test_data.hpp"
#include "mlod/io/export.hpp"
#include "mlod/io/import.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

using namespace mlod;

namespace {

struct BakedFile {
    std::string path;
    LodExportData lods;
    Asset source;
    explicit BakedFile(uint32_t levels) {
        const char* dir = std::getenv("TMPDIR");
        path = std::string(dir && *dir ? dir : "/tmp") + "/mlod_gltf_msft_lod_" + std::to_string(getpid()) + ".glb";
        test::makeBiped(source);
        test::makeDroppedTriangleLevels(source, levels, lods);
        test::CapturedLog log;
        const Result r = exportLodGltf(path.c_str(), source, lods, ExportOptions{}, log.logger());
        INFO(log.joined());
        REQUIRE(r == Result::Ok);
    }
    ~BakedFile() { std::remove(path.c_str()); }
    uint32_t triangles(size_t level) const { return static_cast<uint32_t>(lods.levels[level].indices.size() / 3); }
};

}  // namespace

TEST_CASE("MSFT_lod: a baked file loads only level 0 by default, with an info message", "[io]") {
    BakedFile baked(3);
    REQUIRE(baked.triangles(1) < baked.triangles(0));
    test::CapturedLog log;
    Asset a;
    REQUIRE(importGltf(baked.path.c_str(), {}, log.logger(), a) == Result::Ok);
    CHECK(a.mesh.triangleCount() == baked.triangles(0));
    CHECK(a.mesh.triangleCount() == baked.source.mesh.triangleCount());
    CHECK(a.skeleton.jointCount() == baked.source.skeleton.jointCount());
    CHECK(log.contains("MSFT_lod: loading level 0 only; 2 coarser level nodes are skipped"));
    for (const test::CapturedLog::Entry& e : log.entries)
        if (e.text.find("MSFT_lod") != std::string::npos) CHECK(e.level == LogLevel::Info);
}

TEST_CASE("MSFT_lod: only_mesh still loads exactly the nodes of that mesh, coarser levels included", "[io]") {
    BakedFile baked(3);
    for (int32_t level = 0; level < 3; ++level) {
        INFO("level " << level);
        ImportOptions options;
        options.only_mesh = level;  // the writer makes mesh i for level i
        test::CapturedLog log;
        Asset a;
        REQUIRE(importGltf(baked.path.c_str(), options, log.logger(), a) == Result::Ok);
        CHECK(a.mesh.triangleCount() == baked.triangles(static_cast<size_t>(level)));
        CHECK(!log.contains("loading level 0 only"));
    }
}

TEST_CASE("MSFT_lod: a single-level bake has no chain and loads whole", "[io]") {
    BakedFile baked(1);
    test::CapturedLog log;
    Asset a;
    REQUIRE(importGltf(baked.path.c_str(), {}, log.logger(), a) == Result::Ok);
    CHECK(a.mesh.triangleCount() == baked.triangles(0));
    CHECK(!log.contains("MSFT_lod"));
}
