// The OpenGL functions Aura uses, loaded per context through the context's
// own GetProcAddress (OSMesa, EGL and GLFW dispatch GL differently, so no
// libGL entry point is ever called directly). Internal to src/.
#pragma once

#include <GL/glcorearb.h>

#include <string>

namespace aura {

// Compatibility-profile functions that pixel compositing draws with (thesis
// 4.1.3); glcorearb.h has no types for them, and glext.h's would clash.
typedef void(APIENTRYP AuraPFNGLDRAWPIXELSPROC)(GLsizei width, GLsizei height, GLenum format, GLenum type,
                                                const void* pixels);
typedef void(APIENTRYP AuraPFNGLWINDOWPOS2IPROC)(GLint x, GLint y);

// Every GL function Aura calls: X(pointer type from glcorearb.h, name without
// the "gl" prefix). Add a function here before using it.
#define AURA_GL_FUNCTIONS(X)                                   \
  X(PFNGLGETSTRINGPROC, GetString)                             \
  X(PFNGLGETSTRINGIPROC, GetStringi)                           \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                         \
  X(PFNGLGETFLOATVPROC, GetFloatv)                             \
  X(PFNGLGETBOOLEANVPROC, GetBooleanv)                         \
  X(PFNGLGETERRORPROC, GetError)                               \
  X(PFNGLENABLEPROC, Enable)                                   \
  X(PFNGLDISABLEPROC, Disable)                                 \
  X(PFNGLISENABLEDPROC, IsEnabled)                             \
  X(PFNGLFINISHPROC, Finish)                                   \
  X(PFNGLFLUSHPROC, Flush)                                     \
  X(PFNGLVIEWPORTPROC, Viewport)                               \
  X(PFNGLSCISSORPROC, Scissor)                                 \
  X(PFNGLCLEARCOLORPROC, ClearColor)                           \
  X(PFNGLCLEARDEPTHPROC, ClearDepth)                           \
  X(PFNGLCLEARSTENCILPROC, ClearStencil)                       \
  X(PFNGLCLEARPROC, Clear)                                     \
  X(PFNGLCOLORMASKPROC, ColorMask)                             \
  X(PFNGLDEPTHMASKPROC, DepthMask)                             \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                             \
  X(PFNGLSTENCILFUNCPROC, StencilFunc)                         \
  X(PFNGLSTENCILOPPROC, StencilOp)                             \
  X(PFNGLSTENCILMASKPROC, StencilMask)                         \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                             \
  X(PFNGLCULLFACEPROC, CullFace)                               \
  X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)             \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, BlendEquationSeparate)     \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                         \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                           \
  X(PFNGLDRAWBUFFERPROC, DrawBuffer)                           \
  X(PFNGLREADPIXELSPROC, ReadPixels)                           \
  X(PFNGLGENTEXTURESPROC, GenTextures)                         \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                   \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                         \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                     \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                     \
  X(PFNGLTEXIMAGE1DPROC, TexImage1D)                           \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                           \
  X(PFNGLCOPYTEXSUBIMAGE2DPROC, CopyTexSubImage2D)             \
  X(PFNGLTEXIMAGE3DPROC, TexImage3D)                           \
  X(PFNGLTEXSUBIMAGE1DPROC, TexSubImage1D)                     \
  X(PFNGLTEXSUBIMAGE2DPROC, TexSubImage2D)                     \
  X(PFNGLTEXSUBIMAGE3DPROC, TexSubImage3D)                     \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                           \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                     \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                           \
  X(PFNGLBUFFERDATAPROC, BufferData)                           \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                     \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)           \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                 \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)         \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                           \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                       \
  X(PFNGLCREATESHADERPROC, CreateShader)                       \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                       \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                     \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                         \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)               \
  X(PFNGLDELETESHADERPROC, DeleteShader)                       \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                     \
  X(PFNGLATTACHSHADERPROC, AttachShader)                       \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)           \
  X(PFNGLBINDFRAGDATALOCATIONPROC, BindFragDataLocation)       \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                         \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)             \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                     \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)           \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                             \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                             \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                             \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                             \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                             \
  X(PFNGLUNIFORM1FVPROC, Uniform1fv)                           \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                           \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                           \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)               \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)               \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                 \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)           \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                 \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)       \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)   \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)               \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)         \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)               \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)         \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                 \
  X(AuraPFNGLDRAWPIXELSPROC, DrawPixels)                       \
  X(AuraPFNGLWINDOWPOS2IPROC, WindowPos2i)

// The function table of one context. Only valid while that context is current.
struct GL {
#define AURA_GL_MEMBER(type, name) type name = nullptr;
  AURA_GL_FUNCTIONS(AURA_GL_MEMBER)
#undef AURA_GL_MEMBER
};

// What OSMesaGetProcAddress, eglGetProcAddress and glfwGetProcAddress have in common.
using GLProc = void (*)();
using GLGetProcAddress = GLProc (*)(const char* name);

// Fills every entry of gl. A function that does not load is a RenderError
// naming it, prefixed with who ("osmesa", "egl", "glfw").
void LoadGL(GL& gl, GLGetProcAddress getProcAddress, const std::string& who);

// "<GL_RENDERER>, OpenGL <GL_VERSION>" of the current context. Throws
// RenderError (prefixed with who) unless the context has OpenGL 3.3 or newer.
std::string CheckGLVersion(const GL& gl, const std::string& who);

// Throws RenderError "<what>: OpenGL error 0x...(<name>)" if glGetError reports one.
void CheckGLError(const GL& gl, const std::string& what);

}  // namespace aura
