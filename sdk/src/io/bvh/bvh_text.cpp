#include "io/bvh/bvh_text.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace mlod::bvh {
namespace {

bool isSpace(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
bool isBrace(char c) noexcept { return c == '{' || c == '}'; }

}  // namespace

TextCursor::TextCursor(const char* data, size_t size) noexcept : pos_(data), end_(data + size) {
    if (size >= 3 && std::memcmp(data, "\xEF\xBB\xBF", 3) == 0) pos_ += 3;  // UTF-8 byte order mark
}

void TextCursor::skipSpace() noexcept {
    while (pos_ < end_ && isSpace(*pos_)) {
        if (*pos_ == '\n') ++line_;
        ++pos_;
    }
}

bool TextCursor::atEnd() noexcept {
    skipSpace();
    return pos_ >= end_;
}

std::string_view TextCursor::nextToken() noexcept {
    skipSpace();
    token_line_ = line_;
    const char* start = pos_;
    if (pos_ < end_ && isBrace(*pos_)) {
        ++pos_;
    } else {
        while (pos_ < end_ && !isSpace(*pos_) && !isBrace(*pos_)) ++pos_;
    }
    return std::string_view(start, static_cast<size_t>(pos_ - start));
}

std::string_view TextCursor::restOfLineUntilBrace() noexcept {
    while (pos_ < end_ && (*pos_ == ' ' || *pos_ == '\t')) ++pos_;
    const char* start = pos_;
    while (pos_ < end_ && *pos_ != '\n' && !isBrace(*pos_)) ++pos_;
    const char* stop = pos_;
    while (stop > start && isSpace(stop[-1])) --stop;
    return std::string_view(start, static_cast<size_t>(stop - start));
}

bool TextCursor::lineIsEmpty() noexcept {
    while (pos_ < end_ && *pos_ != '\n' && isSpace(*pos_)) ++pos_;
    return pos_ >= end_ || *pos_ == '\n';
}

bool TextCursor::nextNonBlankLine(std::string_view& line, uint32_t& line_number) noexcept {
    while (pos_ < end_) {
        const char* start = pos_;
        while (pos_ < end_ && *pos_ != '\n') ++pos_;
        const char* stop = pos_;
        const uint32_t number = line_;
        if (pos_ < end_) {  // step over the line break
            ++pos_;
            ++line_;
        }
        while (stop > start && isSpace(stop[-1])) --stop;
        const char* first = start;
        while (first < stop && isSpace(*first)) ++first;
        if (first < stop) {
            line = std::string_view(first, static_cast<size_t>(stop - first));
            line_number = number;
            return true;
        }
    }
    return false;
}

std::string_view nextField(std::string_view& line) noexcept {
    size_t i = 0;
    while (i < line.size() && isSpace(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !isSpace(line[j])) ++j;
    const std::string_view field = line.substr(i, j - i);
    line.remove_prefix(j);
    return field;
}

bool parseDouble(std::string_view text, double& out) noexcept {
    if (!text.empty() && text[0] == '+') text.remove_prefix(1);
    if (text.empty() || text[0] == '+' || (text[0] == '-' && text.size() > 1 && text[1] == '+')) return false;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, out);
    if (ec == std::errc::result_out_of_range && ptr == end) {
        // A number, but past double's range: underflow reads as 0, overflow as infinity
        // (which the caller then reports as non-finite data).
        const size_t e = text.find_first_of("eE");
        bool tiny;
        if (e != std::string_view::npos) {
            tiny = e + 1 < text.size() && text[e + 1] == '-';
        } else {
            const size_t dot = text.find('.');
            const std::string_view whole = text.substr(text[0] == '-' ? 1 : 0, dot == std::string_view::npos ? text.size() : dot);
            tiny = whole.find_first_not_of("0-") == std::string_view::npos;
        }
        out = tiny ? 0.0 : (text[0] == '-' ? -HUGE_VAL : HUGE_VAL);
        return true;
    }
    return ec == std::errc() && ptr == end;
}

bool parseInt(std::string_view text, int64_t& out) noexcept {
    if (!text.empty() && text[0] == '+') text.remove_prefix(1);
    if (text.empty() || text[0] == '+') return false;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, out);
    return ec == std::errc() && ptr == end;
}

const char* quote(std::string_view text, char (&buffer)[48]) noexcept {
    const size_t n = text.size() < 40 ? text.size() : 40;
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        buffer[i] = c >= 0x20 && c < 0x7F ? static_cast<char>(c) : '?';  // keep logs printable
    }
    size_t len = n;
    if (text.size() > n) {
        buffer[len++] = '.';
        buffer[len++] = '.';
        buffer[len++] = '.';
    }
    buffer[len] = '\0';
    return buffer;
}

}  // namespace mlod::bvh
