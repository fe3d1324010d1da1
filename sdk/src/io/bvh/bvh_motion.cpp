#include <cmath>

#include "io/bvh/bvh_document.hpp"
#include "io/bvh/bvh_text.hpp"

namespace mlod::bvh {
namespace {

constexpr int64_t kMaxFrames = 0x7FFFFFFF;

}  // namespace

Result parseMotion(TextCursor& text, Document& doc, const char* path, const Logger& log, const InputLimits& limits) {
    char q[48];
    std::string_view tok = text.nextToken();
    if (tok != "Frames:")
        return fail(log, Result::InvalidFormat, "%s: line %u: expected 'Frames:' after MOTION, found '%s'", path,
                    text.tokenLine(), tok.empty() ? "the end of the file" : quote(tok, q));
    tok = text.nextToken();
    int64_t frames = 0;
    if (!parseInt(tok, frames))
        return fail(log, Result::InvalidFormat, "%s: line %u: 'Frames:' needs a whole number, found '%s'", path,
                    text.tokenLine(), tok.empty() ? "the end of the file" : quote(tok, q));
    if (frames <= 0)
        return fail(log, Result::InvalidData, "%s: line %u: Frames is %lld; a clip needs at least one frame", path,
                    text.tokenLine(), static_cast<long long>(frames));
    if (frames > kMaxFrames)
        return fail(log, Result::Unsupported, "%s: line %u: %lld frames (at most %lld)", path, text.tokenLine(),
                    static_cast<long long>(frames), static_cast<long long>(kMaxFrames));

    tok = text.nextToken();
    const uint32_t time_line = text.tokenLine();
    if (tok != "Frame" || text.nextToken() != "Time:")
        return fail(log, Result::InvalidFormat, "%s: line %u: expected 'Frame Time:' after the frame count", path,
                    time_line);
    tok = text.nextToken();
    double frame_time = 0.0;
    if (!parseDouble(tok, frame_time))
        return fail(log, Result::InvalidFormat, "%s: line %u: 'Frame Time:' needs a number, found '%s'", path,
                    text.tokenLine(), tok.empty() ? "the end of the file" : quote(tok, q));
    // The rate (1 / frame time) and the duration must both be finite, positive floats.
    const float rate = static_cast<float>(1.0 / frame_time);
    if (!(frame_time > 0.0) || !isFinite(rate) || !(rate > 0.0f) ||
        !isFinite(static_cast<float>(frame_time * static_cast<double>(frames))))
        return fail(log, Result::InvalidData, "%s: line %u: Frame Time %g is not a usable positive duration", path,
                    text.tokenLine(), frame_time);
    if (!text.lineIsEmpty())
        return fail(log, Result::InvalidFormat, "%s: line %u: unexpected text after the frame time", path,
                    text.tokenLine());
    // Before any frame is read: the clip's length, rate and key count against the limits.
    Result r = checkLimit(log, path, "frames", static_cast<double>(frames), limits.max_clip_keys, "max_clip_keys");
    if (ok(r))
        r = checkLimit(log, path, "seconds of motion", frame_time * static_cast<double>(frames - 1),
                       limits.max_clip_seconds, "max_clip_seconds");
    if (ok(r)) r = checkLimit(log, path, "frames per second", 1.0 / frame_time, limits.max_sample_rate, "max_sample_rate");
    if (!ok(r)) return r;

    doc.frame_time = frame_time;
    const uint32_t count = doc.values_per_frame;
    // Grow with the data actually present: a huge Frames with a short file must not allocate up front.
    for (int64_t f = 0; f < frames; ++f) {
        std::string_view line;
        uint32_t line_number = 0;
        if (!text.nextNonBlankLine(line, line_number))
            return fail(log, Result::InvalidFormat,
                        "%s: the file ends after %lld of %lld frames (fewer frame lines than Frames says)", path,
                        static_cast<long long>(f), static_cast<long long>(frames));
        const size_t base = doc.values.size();
        doc.values.resize(base + count);
        uint32_t n = 0;
        for (std::string_view field = nextField(line); !field.empty(); field = nextField(line)) {
            if (n == count)
                return fail(log, Result::InvalidFormat, "%s: line %u: frame %lld has more than %u values", path,
                            line_number, static_cast<long long>(f + 1), count);
            double v = 0.0;
            if (!parseDouble(field, v))
                return fail(log, Result::InvalidFormat, "%s: line %u: frame %lld value %u '%s' is not a number", path,
                            line_number, static_cast<long long>(f + 1), n + 1, quote(field, q));
            const float value = static_cast<float>(v);
            if (!isFinite(value))
                return fail(log, Result::InvalidData, "%s: line %u: frame %lld value %u (%s) is not finite", path,
                            line_number, static_cast<long long>(f + 1), n + 1, quote(field, q));
            doc.values[base + n++] = value;
        }
        if (n < count)
            return fail(log, Result::InvalidFormat, "%s: line %u: frame %lld has %u values, expected %u", path,
                        line_number, static_cast<long long>(f + 1), n, count);
    }
    doc.frame_count = static_cast<uint32_t>(frames);
    std::string_view extra;
    uint32_t extra_line = 0;
    if (text.nextNonBlankLine(extra, extra_line))
        logf(log, LogLevel::Warning, "%s: line %u: ignoring text after the last of %u frames", path, extra_line,
             doc.frame_count);
    return Result::Ok;
}

}  // namespace mlod::bvh
