#include "image.hpp"

#include "bitmap_font.hpp"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

Image::Image(int width, int height, Rgba fill)
    : width_(width), height_(height), pixels_(static_cast<size_t>(width) * height, fill) {}

void Image::fillRect(int x, int y, int w, int h, Rgba color) {
    for (int j = y < 0 ? 0 : y; j < y + h && j < height_; ++j)
        for (int i = x < 0 ? 0 : x; i < x + w && i < width_; ++i) at(i, j) = color;
}

int Image::textWidth(const std::string& text, int scale) {
    return text.empty() ? 0 : (static_cast<int>(text.size()) * font::kAdvance - 1) * scale;
}

int Image::drawText(int x, int y, const std::string& text, Rgba color, int scale) {
    int pen = x;
    for (char c : text) {
        const uint8_t* rows = font::glyph(c);
        for (int r = 0; r < font::kGlyphHeight; ++r)
            for (int col = 0; col < font::kGlyphWidth; ++col)
                if (rows[r] & (1u << (font::kGlyphWidth - 1 - col)))
                    fillRect(pen + col * scale, y + r * scale, scale, scale, color);
        pen += font::kAdvance * scale;
    }
    return pen - x;
}

void Image::paste(const Image& src, int x, int y) {
    for (int j = 0; j < src.height(); ++j) {
        if (y + j < 0 || y + j >= height_) continue;
        for (int i = 0; i < src.width(); ++i)
            if (x + i >= 0 && x + i < width_) at(x + i, y + j) = src.at(i, j);
    }
}

bool Image::writePng(const std::string& path, std::string& error) const {
    // RGB (the pictures are opaque): a quarter smaller than RGBA.
    std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
    for (size_t i = 0; i < pixels_.size(); ++i) {
        rgb[3 * i] = pixels_[i].r;
        rgb[3 * i + 1] = pixels_[i].g;
        rgb[3 * i + 2] = pixels_[i].b;
    }
    if (!stbi_write_png(path.c_str(), width_, height_, 3, rgb.data(), width_ * 3)) {
        error = path + ": cannot write the PNG";
        return false;
    }
    return true;
}
