#include "materials.hpp"

#include <tiny_gltf.h>

namespace {
bool endsWith(const std::string& s, const char* suffix) {
    const std::string t(suffix);
    if (s.size() < t.size()) return false;
    for (size_t i = 0; i < t.size(); ++i)
        if ((s[s.size() - t.size() + i] | 0x20) != t[i]) return false;
    return true;
}

// The image of a glTF texture as RGBA8, or -1 (tinygltf decodes every image as it loads).
int imageOf(const tinygltf::Model& model, int texture, MaterialSet& out, std::vector<int>& image_slot) {
    if (texture < 0 || texture >= static_cast<int>(model.textures.size())) return -1;
    const int source = model.textures[texture].source;
    if (source < 0 || source >= static_cast<int>(model.images.size())) return -1;
    if (image_slot[source] != -2) return image_slot[source];
    const tinygltf::Image& img = model.images[source];
    image_slot[source] = -1;
    if (img.width <= 0 || img.height <= 0 || img.bits != 8 || img.component < 3 || img.image.empty()) return -1;
    MaterialImage m;
    m.width = img.width;
    m.height = img.height;
    m.rgba.resize(static_cast<size_t>(img.width) * img.height * 4);
    const size_t n = static_cast<size_t>(img.width) * img.height;
    if (img.image.size() < n * img.component) return -1;
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) m.rgba[4 * i + c] = img.image[i * img.component + c];
        m.rgba[4 * i + 3] = img.component == 4 ? img.image[i * 4 + 3] : 255;
    }
    image_slot[source] = static_cast<int>(out.images.size());
    out.images.push_back(std::move(m));
    return image_slot[source];
}
}  // namespace

bool loadMaterials(const std::string& path, MaterialSet& out, std::string& error) {
    out = MaterialSet{};
    const bool glb = endsWith(path, ".glb");
    if (!glb && !endsWith(path, ".gltf")) return true;
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string warning;
    const bool ok = glb ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                        : loader.LoadASCIIFromFile(&model, &error, &warning, path);
    if (!ok) {
        error = path + ": materials not read: " + error;
        return false;
    }
    std::vector<int> image_slot(model.images.size(), -2);  // -2: not converted yet
    for (const tinygltf::Material& src : model.materials) {
        Material m;
        const std::vector<double>& f = src.pbrMetallicRoughness.baseColorFactor;
        for (size_t c = 0; c < 4 && c < f.size(); ++c) m.base_color[c] = static_cast<float>(f[c]);
        m.image = imageOf(model, src.pbrMetallicRoughness.baseColorTexture.index, out, image_slot);
        out.materials.push_back(m);
    }
    return true;
}
