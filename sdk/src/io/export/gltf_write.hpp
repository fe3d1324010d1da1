// Private to mlod_export: putting a finished glTF on disk. Every file is written under a
// temporary name (path + ".partial") and renamed into place, so a failure never leaves a
// partial file (nor a half-replaced old one).
#pragma once
#include <string>
#include <vector>

#include "mlod/core/log.hpp"

namespace mlod::exporter {

// The .bin a .gltf at `gltf_path` refers to: its base name with each character outside
// [A-Za-z0-9._-] made '_' (tinygltf 2.7 does not percent-decode URIs), plus ".bin".
std::string binUriFor(const std::string& gltf_path);
std::string binPathFor(const std::string& gltf_path);

// `json` and `bin` as one GLB (JSON chunk padded with spaces, BIN chunk with zeros; no BIN
// chunk when `bin` is empty). The JSON's buffer 0 must have no uri and byteLength <= bin size.
Result writeGlb(const std::string& path, const std::string& json, const std::vector<unsigned char>& bin,
                const Logger& log);
// `json` to `path` and `bin` to binPathFor(path); both or neither.
Result writeGltfAndBin(const std::string& path, const std::string& json, const std::vector<unsigned char>& bin,
                       const Logger& log);

}  // namespace mlod::exporter
