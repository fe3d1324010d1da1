// keep_source's animations: every channel with its sampler and accessors, except morph
// weights on the nodes whose mesh the LoD chain replaced (the levels have no morph targets).
#include "io/export/gltf_keep_parts.hpp"

namespace mlod::exporter {

Result keepAnimations(Keeper& k) {
    json animations = json::array();
    const json& source = arrayAt(k.src.json, "animations");
    for (size_t ai = 0; ai < source.size(); ++ai) {
        const json& a = source[ai];
        if (!a.is_object()) continue;
        const json& samplers = arrayAt(a, "samplers");
        json na = a;
        na["channels"] = json::array();
        na["samplers"] = json::array();
        std::vector<int> sampler_map(samplers.size(), -1);
        size_t morph_channels = 0;
        for (const json& ch : arrayAt(a, "channels")) {
            size_t s = 0, node = 0;
            if (!ch.is_object() || !ch.contains("sampler") || !indexIn(ch["sampler"], samplers.size(), s))
                return fail(k.log, Result::InvalidData, "%s: animation %zu has a channel without a valid sampler",
                            k.path(), ai);
            const json* target = ch.contains("target") && ch["target"].is_object() ? &ch["target"] : nullptr;
            const bool on_node = target && target->contains("node") &&
                                 indexIn((*target)["node"], k.node_rewritten.size(), node);
            if (on_node && k.node_rewritten[node] && target->value("path", std::string()) == "weights") {
                ++morph_channels;  // the levels have no morph targets to weigh
                continue;
            }
            if (sampler_map[s] < 0) {
                json ns = samplers[s];
                Result r = copyAccessor(k, ns.value("input", json()), "an animation sampler input", ns["input"]);
                if (ok(r)) r = copyAccessor(k, ns.value("output", json()), "an animation sampler output", ns["output"]);
                if (!ok(r)) return r;
                na["samplers"].push_back(std::move(ns));
                sampler_map[s] = static_cast<int>(na["samplers"].size() - 1);
            }
            json nc = ch;
            nc["sampler"] = sampler_map[s];
            na["channels"].push_back(std::move(nc));
        }
        const std::string name = a.value("name", std::string());
        if (morph_channels > 0)
            logf(k.log, LogLevel::Warning,
                 "%s: animation %zu ('%s'): %zu morph-weight channels dropped (the LoD meshes have no morph targets)",
                 k.path(), ai, name.c_str(), morph_channels);
        if (na["channels"].empty()) {
            logf(k.log, LogLevel::Warning, "%s: animation %zu ('%s') dropped: it only animated morph weights", k.path(),
                 ai, name.c_str());
            continue;
        }
        animations.push_back(std::move(na));
    }
    if (!animations.empty()) k.out["animations"] = std::move(animations);
    return Result::Ok;
}

}  // namespace mlod::exporter
