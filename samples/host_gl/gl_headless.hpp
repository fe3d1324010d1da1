// A headless OpenGL 3.3 core context through EGL's surfaceless platform (Mesa's llvmpipe
// on a machine without a GPU or display). Rendering goes to framebuffer objects.
#pragma once
#include <string>

class HeadlessGl {
public:
    // Creates the context and makes it current; false with `error` saying why.
    bool create(std::string& error);
    ~HeadlessGl();
    const char* renderer() const;

private:
    void* display_ = nullptr;
    void* context_ = nullptr;
};
