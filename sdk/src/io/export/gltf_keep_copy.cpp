// keep_source's copies: buffer views (same offset modulo 4), accessors (sparse ones too) and
// kept meshes byte for byte into the output's one buffer, each once; image URIs.
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <system_error>

#include "io/export/gltf_keep_parts.hpp"

namespace mlod::exporter {

const json& arrayAt(const json& object, const char* key) {
    static const json empty = json::array();
    const auto it = object.find(key);
    return it != object.end() && it->is_array() ? *it : empty;
}

bool indexIn(const json& v, size_t limit, size_t& out) {
    if (!v.is_number_unsigned() && !v.is_number_integer()) return false;
    const int64_t i = v.get<int64_t>();
    if (i < 0 || static_cast<uint64_t>(i) >= limit) return false;
    out = static_cast<size_t>(i);
    return true;
}

bool unsignedAt(const json& object, const char* key, uint64_t fallback, uint64_t& out) {
    const auto it = object.find(key);
    if (it == object.end()) {
        out = fallback;
        return true;
    }
    if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<int64_t>() >= 0)) return false;
    out = it->get<uint64_t>();
    return true;
}

void eraseExtension(json& object, const char* name) {
    const auto it = object.find("extensions");
    if (it == object.end() || !it->is_object()) return;
    it->erase(name);
    if (it->empty()) object.erase("extensions");
}

Result copyView(Keeper& k, const json& ref, const char* what, json& target) {
    const json& views = arrayAt(k.src.json, "bufferViews");
    size_t v = 0;
    if (!indexIn(ref, views.size(), v))
        return fail(k.log, Result::InvalidData, "%s: %s refers to buffer view %s, which does not exist", k.path(), what,
                    ref.dump().c_str());
    if (k.view_map[v] < 0) {
        const json& sv = views[v];
        size_t buffer = 0;
        uint64_t offset = 0, length = 0;
        if (!sv.is_object() || !sv.contains("buffer") || !indexIn(sv["buffer"], k.src.buffers.size(), buffer) ||
            !unsignedAt(sv, "byteOffset", 0, offset) || !unsignedAt(sv, "byteLength", 0, length) ||
            offset > k.src.buffers[buffer].size() || length > k.src.buffers[buffer].size() - offset)
            return fail(k.log, Result::InvalidData, "%s: buffer view %zu lies outside its buffer", k.path(), v);
        // Same offset modulo 4 as in the source, so every accessor inside stays aligned.
        size_t at = (k.bin.size() + 3) & ~size_t(3);
        at += offset % 4;
        k.bin.resize(at, 0);
        const unsigned char* bytes = k.src.buffers[buffer].data() + offset;
        k.bin.insert(k.bin.end(), bytes, bytes + length);
        json nv = sv;
        nv["buffer"] = 0;
        nv["byteOffset"] = at;
        for (const char* meshopt : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
            if (nv.contains("extensions") && nv["extensions"].contains(meshopt)) {
                eraseExtension(nv, meshopt);
                k.drop(meshopt, "its compressed views refer to the input's buffers; the uncompressed fallback is kept");
            }
        }
        k.out["bufferViews"].push_back(std::move(nv));
        k.view_map[v] = static_cast<int>(k.out["bufferViews"].size() - 1);
    }
    target = k.view_map[v];
    return Result::Ok;
}

Result copyAccessor(Keeper& k, const json& ref, const char* what, json& target) {
    const json& accessors = arrayAt(k.src.json, "accessors");
    size_t a = 0;
    if (!indexIn(ref, accessors.size(), a))
        return fail(k.log, Result::InvalidData, "%s: %s refers to accessor %s, which does not exist", k.path(), what,
                    ref.dump().c_str());
    if (k.accessor_map[a] < 0) {
        json na = accessors[a];
        if (!na.is_object()) return fail(k.log, Result::InvalidData, "%s: accessor %zu is not an object", k.path(), a);
        Result r = Result::Ok;
        if (na.contains("bufferView")) r = copyView(k, na["bufferView"], "an accessor", na["bufferView"]);
        if (ok(r) && na.contains("sparse") && na["sparse"].is_object()) {
            json& sparse = na["sparse"];
            for (const char* part : {"indices", "values"})
                if (ok(r) && sparse.contains(part) && sparse[part].is_object() && sparse[part].contains("bufferView"))
                    r = copyView(k, sparse[part]["bufferView"], "a sparse accessor", sparse[part]["bufferView"]);
        }
        if (!ok(r)) return r;
        k.out["accessors"].push_back(std::move(na));
        k.accessor_map[a] = static_cast<int>(k.out["accessors"].size() - 1);
    }
    target = k.accessor_map[a];
    return Result::Ok;
}

// A mesh used by a node we keep: copied with its accessors (materials keep their indices).
Result copyMesh(Keeper& k, size_t m, json& target) {
    if (k.mesh_map[m] < 0) {
        json nm = arrayAt(k.src.json, "meshes")[m];
        if (nm.contains("primitives") && nm["primitives"].is_array()) {
            for (json& p : nm["primitives"]) {
                Result r = Result::Ok;
                if (p.contains("attributes") && p["attributes"].is_object())
                    for (auto& attribute : p["attributes"].items())
                        if (ok(r)) r = copyAccessor(k, attribute.value(), "a kept mesh attribute", attribute.value());
                if (ok(r) && p.contains("indices")) r = copyAccessor(k, p["indices"], "kept mesh indices", p["indices"]);
                if (ok(r) && p.contains("targets") && p["targets"].is_array())
                    for (json& t : p["targets"])
                        if (t.is_object())
                            for (auto& attribute : t.items())
                                if (ok(r)) r = copyAccessor(k, attribute.value(), "a morph target", attribute.value());
                if (!ok(r)) return r;
                if (p.contains("extensions") && p["extensions"].contains("KHR_draco_mesh_compression")) {
                    eraseExtension(p, "KHR_draco_mesh_compression");
                    k.drop("KHR_draco_mesh_compression",
                           "its compressed views refer to the input's buffers; the uncompressed attributes are kept");
                }
            }
        }
        k.out["meshes"].push_back(std::move(nm));
        k.mesh_map[m] = static_cast<int>(k.out["meshes"].size() - 1);
    }
    target = k.mesh_map[m];
    return Result::Ok;
}

std::string percentDecoded(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

namespace {

std::string percentEncoded(const std::string& s) {
    static const char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        }
    }
    return out;
}

}  // namespace

// RFC 4648 base64 from `at` on (white space skipped, decoding stops at '=' or a foreign byte).
std::string base64Decoded(const std::string& text, size_t at) {
    std::string out;
    uint32_t bits = 0;
    int count = 0;
    for (size_t i = at; i < text.size(); ++i) {
        const char c = text[i];
        int v = -1;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        else if (c >= '0' && c <= '9') v = c - '0' + 52;
        else if (c == '+' || c == '-') v = 62;
        else if (c == '/' || c == '_') v = 63;
        else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        else break;
        bits = (bits << 6) | static_cast<uint32_t>(v);
        if ((count += 6) >= 8) {
            count -= 8;
            out.push_back(static_cast<char>((bits >> count) & 0xFF));
        }
    }
    return out;
}

// An external image stays a reference: its URI made relative to the output's directory.
std::string relativeImageUri(Keeper& k, const std::string& uri, const std::string& out_path, size_t image) {
    namespace fs = std::filesystem;
    if (uri.find(':') != std::string::npos) return uri;  // a URL (or data:) means the same from anywhere
    std::error_code ec;
    const fs::path file = fs::absolute(fs::path(k.src.dir) / percentDecoded(uri), ec);
    if (ec || !fs::exists(file, ec))
        logf(k.log, LogLevel::Warning, "%s: image %zu: external file '%s' is missing; the reference is kept as written",
             k.path(), image, uri.c_str());
    fs::path out_dir = fs::absolute(fs::path(out_path), ec).parent_path();
    const fs::path rel = fs::relative(file, out_dir, ec);
    if (ec || rel.empty()) return uri;
    return percentEncoded(rel.generic_string());
}

}  // namespace mlod::exporter
