// An RGBA8 image in memory (row 0 at the top) with what the pictures need: fills, text in
// the built-in font, copies between images, and PNG output (stb_image_write).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

struct Rgba {
    uint8_t r = 0, g = 0, b = 0, a = 255;
};

class Image {
public:
    Image() = default;
    Image(int width, int height, Rgba fill = Rgba{});
    int width() const { return width_; }
    int height() const { return height_; }
    Rgba& at(int x, int y) { return pixels_[static_cast<size_t>(y) * width_ + x]; }
    const Rgba& at(int x, int y) const { return pixels_[static_cast<size_t>(y) * width_ + x]; }
    Rgba* data() { return pixels_.data(); }
    const Rgba* data() const { return pixels_.data(); }

    void fillRect(int x, int y, int w, int h, Rgba color);
    // Text at (x, y) top-left, each font pixel drawn as scale x scale; returns the width drawn.
    int drawText(int x, int y, const std::string& text, Rgba color, int scale = 1);
    static int textWidth(const std::string& text, int scale = 1);
    // Copies `src` with its top-left at (x, y), clipped.
    void paste(const Image& src, int x, int y);
    // False with `error` when the file cannot be written.
    bool writePng(const std::string& path, std::string& error) const;

private:
    int width_ = 0, height_ = 0;
    std::vector<Rgba> pixels_;
};
