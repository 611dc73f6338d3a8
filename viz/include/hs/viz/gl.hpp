// The OpenGL 3.3 core entry points the renderer uses, loaded from the current context's
// GetProcAddress (GLFW's or OSMesa's). Nothing in hs_viz calls a gl* symbol directly.
#pragma once

#include "hs/viz/gl_context.hpp"

#include <GL/glcorearb.h>

#include <string>
#include <vector>

namespace hs::viz {

#define HS_GL_FUNCTIONS(X)                                                  \
  X(PFNGLGETSTRINGPROC, GetString)                                          \
  X(PFNGLGETERRORPROC, GetError)                                            \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                      \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                        \
  X(PFNGLCLEARPROC, Clear)                                                  \
  X(PFNGLENABLEPROC, Enable)                                                \
  X(PFNGLDISABLEPROC, Disable)                                              \
  X(PFNGLVIEWPORTPROC, Viewport)                                            \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                          \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                          \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                          \
  X(PFNGLCULLFACEPROC, CullFace)                                            \
  X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                                  \
  X(PFNGLFINISHPROC, Finish)                                                \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                        \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                      \
  X(PFNGLCREATESHADERPROC, CreateShader)                                    \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                    \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                                  \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                      \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                            \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                    \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                  \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                    \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                      \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                    \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                          \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                  \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                        \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                        \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                            \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                            \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                        \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                        \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                          \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                          \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                          \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                              \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                              \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                        \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                        \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                        \
  X(PFNGLBUFFERDATAPROC, BufferData)                                        \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                  \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                      \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)              \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                        \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                                    \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                              \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                              \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                        \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                            \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                            \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                      \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                      \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)              \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

struct Gl {
#define HS_GL_MEMBER(type, name) type name = nullptr;
  HS_GL_FUNCTIONS(HS_GL_MEMBER)
#undef HS_GL_MEMBER

  /// Loads every entry point; returns the names that are missing (empty: all there).
  std::vector<std::string> load(GetProcAddress get);
};

}  // namespace hs::viz
