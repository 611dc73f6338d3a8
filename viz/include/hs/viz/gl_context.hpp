// The one small interface behind which the platforms sit (STYLE.md habit 8): a current OpenGL 3.3
// core context, from a GLFW window (app/) or off-screen from OSMesa (here). The renderer draws into
// whatever context is current and gets its GL entry points through `proc_address`, so no binary
// links libGL and OSMesa next to each other.
#pragma once

#include "hs/viz/image.hpp"

#include <memory>
#include <string>

namespace hs::viz {

using GlProc = void (*)();
using GetProcAddress = GlProc (*)(const char* name);

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void make_current() = 0;
  virtual GetProcAddress proc_address() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
  /// What the GL driver calls itself (GL_RENDERER / GL_VERSION), for logs and reports.
  virtual std::string description() const = 0;
};

/// Off-screen OSMesa context rendering into its own RGBA buffer (llvmpipe on this machine).
class OffscreenContext final : public GlContext {
 public:
  /// Throws std::runtime_error when OSMesa cannot create a 3.3 core context.
  OffscreenContext(int width, int height);
  ~OffscreenContext() override;
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current() override;
  GetProcAddress proc_address() const override;
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::string description() const override;
  /// The frame rendered so far (call after glFinish), top row first.
  Image read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

}  // namespace hs::viz
