// Reading BVH text: whitespace-separated tokens with line numbers ('{' and '}' are tokens
// even when glued to a word), whole lines for the motion data, and locale-independent numbers.
#pragma once
#include <cstdint>
#include <string_view>

namespace mlod::bvh {

class TextCursor {
public:
    TextCursor(const char* data, size_t size) noexcept;

    // The next token, or an empty view at the end of the text.
    std::string_view nextToken() noexcept;
    // Line of the token last returned (1-based).
    uint32_t tokenLine() const noexcept { return token_line_; }
    // The rest of the current line up to a brace, trimmed (a joint name may contain spaces).
    std::string_view restOfLineUntilBrace() noexcept;
    // True when only spaces remain on the current line; moves past them.
    bool lineIsEmpty() noexcept;
    // Next line that is not blank (without its line break); false at the end of the text.
    bool nextNonBlankLine(std::string_view& line, uint32_t& line_number) noexcept;
    bool atEnd() noexcept;

private:
    void skipSpace() noexcept;
    const char* pos_;
    const char* end_;
    uint32_t line_ = 1;
    uint32_t token_line_ = 1;
};

// Splits `line` at spaces and tabs: the next field, advancing `line` past it; empty at the end.
std::string_view nextField(std::string_view& line) noexcept;

// Whole-token parses (a leading '+' is accepted). False when `text` is not entirely a number;
// "nan" and "inf" parse (callers check finiteness, to report InvalidData rather than InvalidFormat).
bool parseDouble(std::string_view text, double& out) noexcept;
bool parseInt(std::string_view text, int64_t& out) noexcept;

// Copies at most 40 characters of `text` into `buffer` for an error message.
const char* quote(std::string_view text, char (&buffer)[48]) noexcept;

}  // namespace mlod::bvh
