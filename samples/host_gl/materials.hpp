// The engine's side of materials: mlod keeps each triangle range's source material index
// (mlod_material_range.material) but no shading data, as an engine keeps its own material
// system. host_gl reads the glTF's base color factors and base color images itself.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

struct MaterialImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
};

struct Material {
    float base_color[4] = {0.7f, 0.7f, 0.7f, 1.0f};
    int image = -1;  // index into MaterialSet::images, -1 for none
};

struct MaterialSet {
    std::vector<Material> materials;  // by the source's material index
    std::vector<MaterialImage> images;
};

// Base colors and base color images of a .gltf/.glb (a BVH or a file without materials
// gives an empty set: the host's default color). False only for a glTF it cannot parse,
// with `error` saying why (the host then draws the default color).
bool loadMaterials(const std::string& path, MaterialSet& out, std::string& error);
