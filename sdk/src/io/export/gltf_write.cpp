#include "io/export/gltf_write.hpp"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace mlod::exporter {
namespace {

std::string partialPath(const std::string& path) { return path + ".partial"; }

// `bytes` to path.partial, whole, or nothing left behind; says why.
Result writeTemp(const std::string& path, const std::vector<const std::vector<unsigned char>*>& parts,
                 const Logger& log) {
    const std::string temp = partialPath(path);
    FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) return fail(log, Result::IoError, "%s: cannot write: %s", path.c_str(), std::strerror(errno));
    bool written = true;
    int write_errno = 0;
    for (const std::vector<unsigned char>* part : parts) {
        if (part->empty() || !written) continue;
        written = std::fwrite(part->data(), 1, part->size(), f) == part->size();
        if (!written) write_errno = errno;
    }
    const bool closed = std::fclose(f) == 0;
    if (written && closed) return Result::Ok;
    const int reason = written ? errno : write_errno;
    std::remove(temp.c_str());
    return fail(log, Result::IoError, "%s: writing failed: %s", path.c_str(), std::strerror(reason));
}

Result commit(const std::string& path, const Logger& log) {
    std::error_code ec;
    std::filesystem::rename(partialPath(path), path, ec);
    if (!ec) return Result::Ok;
    std::remove(partialPath(path).c_str());
    return fail(log, Result::IoError, "%s: cannot replace the file: %s", path.c_str(), ec.message().c_str());
}

void putU32(std::vector<unsigned char>& out, uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
}

}  // namespace

std::string binUriFor(const std::string& gltf_path) {
    const size_t slash = gltf_path.find_last_of('/');
    const size_t name_at = slash == std::string::npos ? 0 : slash + 1;
    const size_t dot = gltf_path.find_last_of('.');
    const size_t end = dot == std::string::npos || dot < name_at ? gltf_path.size() : dot;
    std::string uri = gltf_path.substr(name_at, end - name_at);
    for (char& ch : uri)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') ch = '_';
    return uri + ".bin";
}

std::string binPathFor(const std::string& gltf_path) {
    const size_t slash = gltf_path.find_last_of('/');
    return gltf_path.substr(0, slash == std::string::npos ? 0 : slash + 1) + binUriFor(gltf_path);
}

Result writeGlb(const std::string& path, const std::string& json, const std::vector<unsigned char>& bin,
                const Logger& log) {
    const size_t json_padded = (json.size() + 3) & ~size_t(3);
    const size_t bin_padded = (bin.size() + 3) & ~size_t(3);
    const uint64_t total = 12 + 8 + json_padded + (bin.empty() ? 0 : 8 + bin_padded);
    if (total > 0xFFFFFFFFull)
        return fail(log, Result::LimitExceeded, "%s: %llu bytes do not fit a GLB (4 GiB at most)", path.c_str(),
                    static_cast<unsigned long long>(total));
    std::vector<unsigned char> head;
    putU32(head, 0x46546C67);  // "glTF"
    putU32(head, 2);
    putU32(head, static_cast<uint32_t>(total));
    putU32(head, static_cast<uint32_t>(json_padded));
    putU32(head, 0x4E4F534A);  // "JSON"
    head.insert(head.end(), json.begin(), json.end());
    head.resize(20 + json_padded, ' ');
    std::vector<unsigned char> bin_head, bin_tail(bin_padded - bin.size(), 0);
    if (!bin.empty()) {
        putU32(bin_head, static_cast<uint32_t>(bin_padded));
        putU32(bin_head, 0x004E4942);  // "BIN\0"
    }
    const Result r = writeTemp(path, {&head, &bin_head, &bin, &bin_tail}, log);
    return ok(r) ? commit(path, log) : r;
}

Result writeGltfAndBin(const std::string& path, const std::string& json, const std::vector<unsigned char>& bin,
                       const Logger& log) {
    const std::string bin_path = binPathFor(path);
    const std::vector<unsigned char> text(json.begin(), json.end());
    Result r = writeTemp(bin_path, {&bin}, log);
    if (!ok(r)) return r;
    r = writeTemp(path, {&text}, log);
    if (!ok(r)) {
        std::remove(partialPath(bin_path).c_str());
        return r;
    }
    r = commit(bin_path, log);
    if (!ok(r)) {
        std::remove(partialPath(path).c_str());
        return r;
    }
    r = commit(path, log);
    if (!ok(r)) std::remove(bin_path.c_str());  // a .bin without its .gltf is no result
    return r;
}

}  // namespace mlod::exporter
