// The OpenGL 3.3 core functions host_gl calls, loaded at run time from the context's
// loader (eglGetProcAddress headless, glfwGetProcAddress in a window): no GLEW, no glad.
// Called as gl::Clear(...), so nothing clashes with a system libGL's symbols.
#pragma once
#include <GL/glcorearb.h>

#define HOST_GL_FUNCTIONS(X)                                                                                  \
    X(PFNGLGETERRORPROC, GetError) X(PFNGLGETSTRINGPROC, GetString) X(PFNGLFINISHPROC, Finish)                \
    X(PFNGLCLEARPROC, Clear) X(PFNGLCLEARCOLORPROC, ClearColor) X(PFNGLVIEWPORTPROC, Viewport) X(PFNGLSCISSORPROC, Scissor) \
    X(PFNGLENABLEPROC, Enable) X(PFNGLDISABLEPROC, Disable) X(PFNGLDEPTHFUNCPROC, DepthFunc)                  \
    X(PFNGLDEPTHMASKPROC, DepthMask) X(PFNGLPOLYGONMODEPROC, PolygonMode)                                     \
    X(PFNGLPOLYGONOFFSETPROC, PolygonOffset) X(PFNGLLINEWIDTHPROC, LineWidth) X(PFNGLBLENDFUNCPROC, BlendFunc) \
    X(PFNGLGENBUFFERSPROC, GenBuffers) X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                               \
    X(PFNGLBINDBUFFERPROC, BindBuffer) X(PFNGLBUFFERDATAPROC, BufferData)                                     \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData) X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                     \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)           \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer) \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                              \
    X(PFNGLVERTEXATTRIB1FPROC, VertexAttrib1f)                                                                \
    X(PFNGLCREATESHADERPROC, CreateShader) X(PFNGLDELETESHADERPROC, DeleteShader)                             \
    X(PFNGLSHADERSOURCEPROC, ShaderSource) X(PFNGLCOMPILESHADERPROC, CompileShader)                           \
    X(PFNGLGETSHADERIVPROC, GetShaderiv) X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                       \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram) X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                         \
    X(PFNGLATTACHSHADERPROC, AttachShader) X(PFNGLLINKPROGRAMPROC, LinkProgram)                               \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv) X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                   \
    X(PFNGLUSEPROGRAMPROC, UseProgram) X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                     \
    X(PFNGLUNIFORM1IPROC, Uniform1i) X(PFNGLUNIFORM1FPROC, Uniform1f) X(PFNGLUNIFORM3FVPROC, Uniform3fv)       \
    X(PFNGLUNIFORM4FVPROC, Uniform4fv) X(PFNGLUNIFORM1IVPROC, Uniform1iv)                                     \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                                            \
    X(PFNGLGENTEXTURESPROC, GenTextures) X(PFNGLDELETETEXTURESPROC, DeleteTextures)                           \
    X(PFNGLBINDTEXTUREPROC, BindTexture) X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                             \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D) X(PFNGLTEXPARAMETERIPROC, TexParameteri)                               \
    X(PFNGLTEXBUFFERPROC, TexBuffer) X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap)                               \
    X(PFNGLPIXELSTOREIPROC, PixelStorei) X(PFNGLREADPIXELSPROC, ReadPixels)                                   \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)           \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer) X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)   \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)       \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer) X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)       \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample)                                \
    X(PFNGLDRAWELEMENTSPROC, DrawElements) X(PFNGLDRAWARRAYSPROC, DrawArrays)

namespace gl {
#define HOST_GL_DECLARE(type, name) extern type name;
HOST_GL_FUNCTIONS(HOST_GL_DECLARE)
#undef HOST_GL_DECLARE

using ProcLoader = void* (*)(const char* name);

// Loads every function above; false (naming the first missing one on stderr) if any is absent.
bool load(ProcLoader loader);
}  // namespace gl
