#include "hs/viz/gl.hpp"

namespace hs::viz {

std::vector<std::string> Gl::load(GetProcAddress get) {
  std::vector<std::string> missing;
#define HS_GL_LOAD(type, name)                                \
  name = reinterpret_cast<type>(get("gl" #name));             \
  if (name == nullptr) missing.emplace_back("gl" #name);
  HS_GL_FUNCTIONS(HS_GL_LOAD)
#undef HS_GL_LOAD
  return missing;
}

}  // namespace hs::viz
