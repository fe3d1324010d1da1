// Writes the files tests/export/validate.mjs checks with Khronos's glTF-Validator: every
// bundled glTF asset with 2 and 3 levels, the generated biped and tube, and .gltf + .bin
// variants. Usage: mlod_export_validation_set OUT_DIR. Exit 0 when every file was written.
#include <cstdio>
#include <string>
#include <sys/stat.h>

#include "export/lod_test_data.hpp"
#include "mlod/io/export.hpp"
#include "mlod/io/import.hpp"
#include "support/generated_rigs.hpp"
#include "support/test_support.hpp"

namespace {

void printLog(mlod::LogLevel, const char* message, void*) { std::fprintf(stderr, "%s\n", message); }

bool writeLevels(const mlod::Asset& asset, uint32_t levels, const std::string& path) {
    mlod::LodExportData lods;
    mlod::test::makeDroppedTriangleLevels(asset, levels, lods);
    const mlod::Logger log{printLog, nullptr};
    if (!mlod::ok(mlod::exportLodGltf(path.c_str(), asset, lods, mlod::ExportOptions{}, log))) return false;
    std::printf("wrote %s (%u levels)\n", path.c_str(), levels);
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: mlod_export_validation_set OUT_DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    ::mkdir(dir.c_str(), 0755);
    const mlod::Logger log{printLog, nullptr};
    struct Source {
        const char* path;
        const char* stem;
    };
    const Source sources[] = {
        {"cesium-man/CesiumMan.glb", "cesium_man"},          {"fox/Fox.glb", "fox"},
        {"male-base-mesh/male_base_mesh.glb", "male_base"},  {"quaternius-wizard/Wizard.glb", "wizard"},
        {"rigged-figure/RiggedFigure.glb", "rigged_figure"}, {"rigged-simple/RiggedSimple.glb", "rigged_simple"},
        {"robot-expressive/RobotExpressive.glb", "robot"},   {"simple-skin/SimpleSkin.gltf", "simple_skin"},
    };
    bool all = true;
    for (const Source& s : sources) {
        mlod::Asset asset;
        if (!mlod::ok(mlod::loadAsset(mlod::test::assetPath(s.path).c_str(), mlod::ImportOptions{}, log, asset))) {
            all = false;
            continue;
        }
        all &= writeLevels(asset, 2, dir + "/" + s.stem + "_2.glb");
        all &= writeLevels(asset, 3, dir + "/" + s.stem + "_3.glb");
    }
    mlod::Asset biped;
    mlod::test::makeBiped(biped);
    all &= writeLevels(biped, 3, dir + "/biped_3.glb");
    all &= writeLevels(biped, 3, dir + "/biped_3.gltf");
    mlod::Asset tube;
    mlod::test::makeTube(tube, 12, 5000);
    all &= writeLevels(tube, 3, dir + "/tube_3.glb");
    all &= writeLevels(tube, 1, dir + "/tube_1.gltf");
    mlod::Asset forest;
    mlod::test::makeTube(forest, 5, 600, 8);
    mlod::test::addSecondRoot(forest);
    all &= writeLevels(forest, 2, dir + "/forest_2.glb");
    return all ? 0 : 1;
}
