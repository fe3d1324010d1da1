#include <cstdio>
#include <cstring>

#include "io/bvh/bvh_document.hpp"
#include "io/bvh/bvh_text.hpp"

namespace mlod::bvh {
namespace {

constexpr int32_t kEndSite = -2;

// One open '{': a joint (index) or an End Site, and what it has declared so far.
struct OpenBlock {
    int32_t joint = kEndSite;
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
};

bool equalsIgnoringCase(std::string_view a, const char* b) {
    if (a.size() != std::strlen(b)) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        const char x = a[i] >= 'A' && a[i] <= 'Z' ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
        const char y = b[i] >= 'A' && b[i] <= 'Z' ? static_cast<char>(b[i] - 'A' + 'a') : b[i];
        if (x != y) return false;
    }
    return true;
}

bool channelFromName(std::string_view name, Channel& out) {
    static constexpr const char* kNames[6] = {"Xposition", "Yposition", "Zposition",
                                              "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i) {
        // Exporters disagree on the capital ("XPosition"): compare without case.
        if (equalsIgnoringCase(name, kNames[i])) {
            out = static_cast<Channel>(i);
            return true;
        }
    }
    return false;
}

class HierarchyParser {
public:
    HierarchyParser(TextCursor& text, Document& doc, const char* path, const Logger& log, const InputLimits& limits)
        : text_(text), doc_(doc), path_(path), log_(log), limits_(limits) {}

    Result run() {
        std::string_view tok = text_.nextToken();
        if (tok != "HIERARCHY")
            return fail(log_, Result::InvalidFormat, "%s: line %u: expected 'HIERARCHY' at the start, found '%s'",
                        path_, text_.tokenLine(), quoted(tok));
        for (;;) {
            tok = text_.nextToken();
            const uint32_t line = text_.tokenLine();
            Result r = Result::Ok;
            if (tok.empty()) {
                return open_.empty() ? fail(log_, Result::InvalidFormat, "%s: line %u: the file ends without a MOTION section",
                                            path_, line)
                                     : fail(log_, Result::InvalidFormat,
                                            "%s: line %u: the file ends inside %s (truncated, or a '}' is missing)",
                                            path_, line, blockName());
            } else if (open_.empty()) {
                if (tok == "ROOT") r = openJoint(kNoParentIndex);
                else if (tok == "MOTION") return doc_.joints.empty() ? fail(log_, Result::InvalidFormat,
                                                                            "%s: line %u: MOTION before any ROOT", path_, line)
                                                                     : Result::Ok;
                else if (tok == "}") r = fail(log_, Result::InvalidFormat, "%s: line %u: unbalanced braces: '}' with no open joint", path_, line);
                else r = fail(log_, Result::InvalidFormat, "%s: line %u: expected ROOT or MOTION, found '%s'", path_, line, quoted(tok));
            } else if (tok == "OFFSET") {
                r = readOffset(line);
            } else if (tok == "CHANNELS") {
                r = readChannels(line);
            } else if (tok == "JOINT") {
                r = beginChild(line, "JOINT");
                if (ok(r)) r = openJoint(open_.back().joint);
            } else if (tok == "End") {
                r = beginChild(line, "End Site");
                if (ok(r)) r = openEndSite(line);
            } else if (tok == "}") {
                r = closeBlock(line);
            } else if (tok == "MOTION" || tok == "ROOT") {
                r = fail(log_, Result::InvalidFormat, "%s: line %u: %.*s inside %s (unbalanced braces: a '}' is missing)",
                         path_, line, static_cast<int>(tok.size()), tok.data(), blockName());
            } else {
                r = fail(log_, Result::InvalidFormat, "%s: line %u: unexpected '%s' in %s", path_, line, quoted(tok),
                         blockName());
            }
            if (!ok(r)) return r;
        }
    }

private:
    static constexpr int32_t kNoParentIndex = -1;

    const char* quoted(std::string_view text) { return quote(text, quote_); }

    const char* blockName() {
        if (open_.empty()) return "the hierarchy";
        const OpenBlock& b = open_.back();
        if (b.joint == kEndSite) {
            std::snprintf(block_name_, sizeof(block_name_), "an End Site of joint '%s'",
                          quote(doc_.joints[open_[open_.size() - 2].joint].name, name_quote_));
        } else {
            std::snprintf(block_name_, sizeof(block_name_), "joint '%s'", quote(doc_.joints[b.joint].name, name_quote_));
        }
        return block_name_;
    }

    Result expectOpenBrace(const char* what) {
        const std::string_view tok = text_.nextToken();
        if (tok != "{")
            return fail(log_, Result::InvalidFormat, "%s: line %u: expected '{' after %s, found '%s'", path_,
                        text_.tokenLine(), what, tok.empty() ? "the end of the file" : quoted(tok));
        return Result::Ok;
    }

    Result openJoint(int32_t parent) {
        const uint32_t line = text_.tokenLine();
        const std::string_view name = text_.restOfLineUntilBrace();
        if (name.empty())
            return fail(log_, Result::InvalidFormat, "%s: line %u: a joint without a name", path_, line);
        if (doc_.joints.size() >= kMaxJoints)
            return fail(log_, Result::Unsupported, "%s: line %u: more than %u joints", path_, line, kMaxJoints);
        char what[64];
        std::snprintf(what, sizeof what, "joints by line %u", line);
        Result r = checkLimit(log_, path_, what, static_cast<double>(doc_.joints.size() + 1), limits_.max_joints,
                              "max_joints");
        // Only joint blocks can hold a joint, so the open blocks are this joint's ancestors.
        std::snprintf(what, sizeof what, "joints in one chain by line %u", line);
        if (ok(r))
            r = checkLimit(log_, path_, what, static_cast<double>(open_.size() + 1), limits_.max_chain_depth,
                           "max_chain_depth");
        if (!ok(r)) return r;
        Joint j;
        j.name.assign(name.data(), name.size());
        j.parent = parent;
        doc_.joints.push_back(std::move(j));
        r = expectOpenBrace("a joint name");
        if (!ok(r)) return r;
        OpenBlock b;
        b.joint = static_cast<int32_t>(doc_.joints.size() - 1);
        open_.push_back(b);
        return Result::Ok;
    }

    Result openEndSite(uint32_t line) {
        if (text_.nextToken() != "Site")
            return fail(log_, Result::InvalidFormat, "%s: line %u: expected 'End Site'", path_, line);
        Result r = expectOpenBrace("End Site");
        if (!ok(r)) return r;
        ++doc_.end_sites;
        open_.push_back(OpenBlock{});
        return Result::Ok;
    }

    // A child (JOINT or End Site) may only follow the parent's OFFSET and CHANNELS.
    Result beginChild(uint32_t line, const char* what) {
        OpenBlock& b = open_.back();
        if (b.joint == kEndSite)
            return fail(log_, Result::InvalidFormat, "%s: line %u: %s inside %s (an End Site has no children)", path_,
                        line, what, blockName());
        if (!b.has_offset || !b.has_channels)
            return fail(log_, Result::InvalidFormat, "%s: line %u: %s before the OFFSET and CHANNELS of %s", path_,
                        line, what, blockName());
        b.has_children = true;
        return Result::Ok;
    }

    Result readOffset(uint32_t line) {
        OpenBlock& b = open_.back();
        if (b.has_offset)
            return fail(log_, Result::InvalidFormat, "%s: line %u: a second OFFSET in %s", path_, line, blockName());
        if (b.has_children)
            return fail(log_, Result::InvalidFormat, "%s: line %u: OFFSET after the children of %s", path_, line, blockName());
        double v[3];
        for (double& x : v) {
            const std::string_view tok = text_.nextToken();
            if (!parseDouble(tok, x))
                return fail(log_, Result::InvalidFormat, "%s: line %u: OFFSET of %s needs 3 numbers, found '%s'", path_,
                            text_.tokenLine(), blockName(), tok.empty() ? "the end of the file" : quoted(tok));
            if (!isFinite(static_cast<float>(x)))
                return fail(log_, Result::InvalidData, "%s: line %u: OFFSET of %s is not finite", path_,
                            text_.tokenLine(), blockName());
        }
        b.has_offset = true;
        if (b.joint != kEndSite)
            doc_.joints[b.joint].offset = Vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
        return Result::Ok;
    }

    Result readChannels(uint32_t line) {
        OpenBlock& b = open_.back();
        if (b.joint == kEndSite)
            return fail(log_, Result::InvalidFormat, "%s: line %u: CHANNELS in %s (End Sites have none)", path_, line,
                        blockName());
        if (b.has_channels)
            return fail(log_, Result::InvalidFormat, "%s: line %u: a second CHANNELS in %s", path_, line, blockName());
        if (b.has_children)
            return fail(log_, Result::InvalidFormat, "%s: line %u: CHANNELS after the children of %s", path_, line, blockName());
        const std::string_view count_tok = text_.nextToken();
        int64_t count = 0;
        if (!parseInt(count_tok, count))
            return fail(log_, Result::InvalidFormat, "%s: line %u: CHANNELS of %s needs a count, found '%s'", path_,
                        text_.tokenLine(), blockName(), quoted(count_tok));
        // 7 or more cannot be BVH (there are 6 channel kinds); 0, 1, 2, 4, 5 are BVH that mlod does not read.
        if (count < 0 || count > 6)
            return fail(log_, Result::InvalidFormat, "%s: line %u: %s declares %lld channels (BVH has at most 6)", path_,
                        line, blockName(), static_cast<long long>(count));
        if (count != 3 && count != 6)
            return fail(log_, Result::Unsupported,
                        "%s: line %u: %s declares %lld channels; mlod reads 3 (rotations) or 6 (positions and rotations)",
                        path_, line, blockName(), static_cast<long long>(count));
        Joint& j = doc_.joints[b.joint];
        bool seen[6] = {};
        for (int64_t i = 0; i < count; ++i) {
            const std::string_view tok = text_.nextToken();
            Channel c;
            if (!channelFromName(tok, c))
                return fail(log_, Result::InvalidFormat, "%s: line %u: unknown channel '%s' in %s", path_,
                            text_.tokenLine(), tok.empty() ? "(end of file)" : quoted(tok), blockName());
            if (seen[static_cast<int>(c)])
                return fail(log_, Result::InvalidFormat, "%s: line %u: channel '%s' listed twice in %s", path_,
                            text_.tokenLine(), quoted(tok), blockName());
            seen[static_cast<int>(c)] = true;
            j.channels[i] = c;
        }
        if (count == 3 && !(seen[3] && seen[4] && seen[5]))
            return fail(log_, Result::Unsupported,
                        "%s: line %u: %s has 3 channels that are not the 3 rotations; mlod does not read those", path_,
                        line, blockName());
        j.channel_count = static_cast<uint32_t>(count);
        j.first_value = doc_.values_per_frame;
        doc_.values_per_frame += j.channel_count;
        b.has_channels = true;
        return Result::Ok;
    }

    Result closeBlock(uint32_t line) {
        const OpenBlock& b = open_.back();
        if (!b.has_offset)
            return fail(log_, Result::InvalidFormat, "%s: line %u: %s has no OFFSET", path_, line, blockName());
        if (b.joint != kEndSite && !b.has_channels)
            return fail(log_, Result::InvalidFormat, "%s: line %u: %s has no CHANNELS", path_, line, blockName());
        open_.pop_back();
        return Result::Ok;
    }

    TextCursor& text_;
    Document& doc_;
    const char* path_;
    const Logger& log_;
    const InputLimits& limits_;
    std::vector<OpenBlock> open_;  // the explicit stack that replaces recursion
    char quote_[48];       // a token quoted in a message
    char name_quote_[48];  // the open block's name (a separate buffer: both can appear in one message)
    char block_name_[96];
};

}  // namespace

Result parseHierarchy(TextCursor& text, Document& doc, const char* path, const Logger& log,
                      const InputLimits& limits) {
    return HierarchyParser(text, doc, path, log, limits).run();
}

}  // namespace mlod::bvh
