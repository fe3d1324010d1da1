// A tiny built-in 5x7 bitmap font (upper case, digits, the punctuation the pictures use;
// lower case prints as upper case) for labels drawn into the read-back images.
#pragma once
#include <cstdint>

namespace font {
constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kAdvance = 6, kLineHeight = 9;

// Row bits of `c` (bit 4 is the leftmost column), 7 rows; a box for characters it lacks.
const uint8_t* glyph(char c);
}  // namespace font
