#pragma once

/// @file
/// Internal to vantage_sim: libOSMesa loaded at run time and the OpenGL entry points the renderer
/// uses, fetched through OSMesaGetProcAddress. Nothing here links against libOSMesa or libGL, so a
/// program that never renders runs without them, and one that renders without them gets an
/// InputError instead of a loader failure at start-up.

#include <string>

#include <GL/osmesa.h>

namespace vantage::sim::internal {

// The GL entry points the renderer calls: fixed-function GL 1.x, and GL 2.0's shaders (only the
// tags use one). One line per function: X(name without the gl prefix, return type, parameters).
#define VANTAGE_GL_FUNCTIONS(X)                                                     \
  X(AttachShader, void, (GLuint, GLuint))                                           \
  X(CompileShader, void, (GLuint))                                                  \
  X(CreateProgram, GLuint, ())                                                      \
  X(CreateShader, GLuint, (GLenum))                                                 \
  X(DeleteProgram, void, (GLuint))                                                  \
  X(DeleteShader, void, (GLuint))                                                   \
  X(GetProgramInfoLog, void, (GLuint, GLsizei, GLsizei*, GLchar*))                  \
  X(GetProgramiv, void, (GLuint, GLenum, GLint*))                                   \
  X(GetShaderInfoLog, void, (GLuint, GLsizei, GLsizei*, GLchar*))                   \
  X(GetShaderiv, void, (GLuint, GLenum, GLint*))                                    \
  X(GetUniformLocation, GLint, (GLuint, const GLchar*))                             \
  X(LinkProgram, void, (GLuint))                                                    \
  X(ShaderSource, void, (GLuint, GLsizei, const GLchar* const*, const GLint*))      \
  X(Uniform1f, void, (GLint, GLfloat))                                              \
  X(Uniform1i, void, (GLint, GLint))                                                \
  X(UseProgram, void, (GLuint))                                                     \
  X(BindTexture, void, (GLenum, GLuint))                                            \
  X(Clear, void, (GLbitfield))                                                      \
  X(CullFace, void, (GLenum))                                                       \
  X(ClearColor, void, (GLclampf, GLclampf, GLclampf, GLclampf))                     \
  X(DeleteTextures, void, (GLsizei, const GLuint*))                                 \
  X(DepthFunc, void, (GLenum))                                                      \
  X(Disable, void, (GLenum))                                                        \
  X(DrawArrays, void, (GLenum, GLint, GLsizei))                                     \
  X(Enable, void, (GLenum))                                                         \
  X(Finish, void, ())                                                               \
  X(FrontFace, void, (GLenum))                                                      \
  X(GenTextures, void, (GLsizei, GLuint*))                                          \
  X(GetError, GLenum, ())                                                           \
  X(InterleavedArrays, void, (GLenum, GLsizei, const GLvoid*))                      \
  X(LoadMatrixd, void, (const GLdouble*))                                           \
  X(MatrixMode, void, (GLenum))                                                     \
  X(PixelStorei, void, (GLenum, GLint))                                             \
  X(Scissor, void, (GLint, GLint, GLsizei, GLsizei))                                \
  X(ShadeModel, void, (GLenum))                                                     \
  X(TexImage2D, void,                                                               \
    (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const GLvoid*)) \
  X(TexParameteri, void, (GLenum, GLenum, GLint))                                   \
  X(Viewport, void, (GLint, GLint, GLsizei, GLsizei))

/// The OSMesa functions and GL entry points of one loaded libOSMesa. Valid for the life of the
/// process (the library is never unloaded: Mesa and LLVM do not support it).
struct OsMesaApi {
  std::string library;  ///< the path or soname it was loaded from

  OSMesaContext (*CreateContextExt)(GLenum format, GLint depth_bits, GLint stencil_bits,
                                    GLint accum_bits, OSMesaContext sharelist) = nullptr;
  void (*DestroyContext)(OSMesaContext context) = nullptr;
  GLboolean (*MakeCurrent)(OSMesaContext context, void* buffer, GLenum type, GLsizei width,
                           GLsizei height) = nullptr;

#define VANTAGE_GL_DECLARE(name, ret, params) ret(*name) params = nullptr;
  VANTAGE_GL_FUNCTIONS(VANTAGE_GL_DECLARE)
#undef VANTAGE_GL_DECLARE
};

/// The environment variable that overrides the library LoadOsMesa opens.
inline constexpr const char* kOsMesaLibraryVariable = "VANTAGE_OSMESA_LIBRARY";

/// The library opened when VANTAGE_OSMESA_LIBRARY is unset or empty: Mesa's stable soname.
inline constexpr const char* kDefaultOsMesaLibrary = "libOSMesa.so.8";

/// Loads libOSMesa (the library VANTAGE_OSMESA_LIBRARY names, else libOSMesa.so.8) and resolves
/// every entry point. Sets LP_NUM_THREADS to 0 (llvmpipe rasterises on the calling thread) unless
/// the environment already sets it. A successful load is cached per library for the process; a
/// failed one is retried on the next call. Thread-safe.
/// @throws InputError naming the library, and the loader's reason, when it cannot be opened or
/// lacks an entry point.
const OsMesaApi& LoadOsMesa();

}  // namespace vantage::sim::internal
