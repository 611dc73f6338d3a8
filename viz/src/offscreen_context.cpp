#include "hs/viz/gl_context.hpp"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <stdexcept>

namespace hs::viz {

namespace {

// OSMesa is opened at run time with local symbols, so its gl* entry points never interpose on
// those of a libGL that a GLFW window may load into the same process.
struct OsMesaLibrary {
  void* handle = nullptr;
  decltype(&OSMesaCreateContextAttribs) create = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaPixelStore) pixel_store = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;

  OsMesaLibrary() {
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
      handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (handle) break;
    }
    if (!handle) return;
    create = reinterpret_cast<decltype(create)>(dlsym(handle, "OSMesaCreateContextAttribs"));
    destroy = reinterpret_cast<decltype(destroy)>(dlsym(handle, "OSMesaDestroyContext"));
    make_current = reinterpret_cast<decltype(make_current)>(dlsym(handle, "OSMesaMakeCurrent"));
    pixel_store = reinterpret_cast<decltype(pixel_store)>(dlsym(handle, "OSMesaPixelStore"));
    get_proc = reinterpret_cast<decltype(get_proc)>(dlsym(handle, "OSMesaGetProcAddress"));
  }
  bool ok() const { return handle && create && destroy && make_current && pixel_store && get_proc; }
};

const OsMesaLibrary& osmesa() {
  static const OsMesaLibrary lib;  // loaded once per process, never unloaded
  return lib;
}

}  // namespace

struct OffscreenContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;
};

OffscreenContext::OffscreenContext(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw std::runtime_error("off-screen context: size must be 1..8192 pixels per side");
  if (!osmesa().ok()) throw std::runtime_error("OSMesa (libOSMesa.so.8) is not installed");
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->ctx = osmesa().create(attribs, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core context");
  impl_->buffer.resize(static_cast<std::size_t>(width) * height * 4);
  make_current();
}

OffscreenContext::~OffscreenContext() {
  if (impl_->ctx) osmesa().destroy(impl_->ctx);
}

void OffscreenContext::make_current() {
  if (!osmesa().make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
  osmesa().pixel_store(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top row
}

GetProcAddress OffscreenContext::proc_address() const {
  return [](const char* name) -> GlProc { return reinterpret_cast<GlProc>(osmesa().get_proc(name)); };
}

std::string OffscreenContext::description() const {
  using GetString = const unsigned char* (*)(unsigned);
  const auto get = reinterpret_cast<GetString>(osmesa().get_proc("glGetString"));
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
