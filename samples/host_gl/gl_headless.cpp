#include "gl_headless.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "gl_api.hpp"

namespace {
void* eglLoader(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }
}  // namespace

bool HeadlessGl::create(std::string& error) {
    const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const std::string client = extensions ? extensions : "";
    if (client.find("EGL_MESA_platform_surfaceless") == std::string::npos) {
        error = "EGL has no surfaceless platform (EGL_MESA_platform_surfaceless; install libegl-mesa0)";
        return false;
    }
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
        error = "EGL has no eglGetPlatformDisplayEXT";
        return false;
    }
    EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
        error = "eglInitialize failed on the surfaceless platform";
        return false;
    }
    display_ = display;
    if (!eglBindAPI(EGL_OPENGL_API)) {
        error = "EGL cannot bind desktop OpenGL";
        return false;
    }
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context == EGL_NO_CONTEXT) {
        error = "EGL could not create an OpenGL 3.3 core context without a config (EGL_KHR_no_config_context)";
        return false;
    }
    context_ = context;
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        error = "eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context)";
        return false;
    }
    if (!gl::load(eglLoader)) {
        error = "the OpenGL driver lacks a 3.3 core function";
        return false;
    }
    return true;
}

const char* HeadlessGl::renderer() const {
    return gl::GetString ? reinterpret_cast<const char*>(gl::GetString(GL_RENDERER)) : "";
}

HeadlessGl::~HeadlessGl() {
    if (display_) {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_) eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }
}
