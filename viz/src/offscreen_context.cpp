#include "hs/viz/gl_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

namespace hs::viz {

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;
};

OffscreenContext::OffscreenContext(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw std::runtime_error("off-screen context: size must be 1..8192 pixels per side");
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core context");
  impl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  make_current();
}

OffscreenContext::~OffscreenContext() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

void OffscreenContext::make_current() {
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top row
}

GetProcAddress OffscreenContext::proc_address() const {
  return [](const char* name) -> GlProc { return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name)); };
}

std::string OffscreenContext::description() const {
  using GetString = const unsigned char* (*)(unsigned);
  const auto get = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  const auto* renderer = get ? get(0x1F01 /* GL_RENDERER */) : nullptr;
  const auto* version = get ? get(0x1F02 /* GL_VERSION */) : nullptr;
  return std::string(renderer ? reinterpret_cast<const char*>(renderer) : "?") + ", OpenGL " +
         (version ? reinterpret_cast<const char*>(version) : "?");
}

Image OffscreenContext::read() const {
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba = impl_->buffer;
  return img;
}

}  // namespace hs::viz
