#include "hs/viz/image.hpp"

#include "hs/common/error.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstring>

namespace hs::viz {

Image::Image(int w, int h, std::uint32_t fill) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4) {
  const std::uint8_t c[4] = {static_cast<std::uint8_t>(fill >> 24), static_cast<std::uint8_t>(fill >> 16),
                             static_cast<std::uint8_t>(fill >> 8), static_cast<std::uint8_t>(fill)};
  for (std::size_t i = 0; i < rgba.size(); i += 4) std::memcpy(&rgba[i], c, 4);
}

void Image::flip_vertical() {
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < height / 2; ++y) {
    std::uint8_t* a = rgba.data() + row * static_cast<std::size_t>(y);
    std::uint8_t* b = rgba.data() + row * static_cast<std::size_t>(height - 1 - y);
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
}

void write_png(const std::filesystem::path& file, const Image& image) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw InputError({file.string()}, "cannot write an empty or malformed image");
  const auto tmp = std::filesystem::path(file.string() + ".tmp");
  if (!stbi_write_png(tmp.string().c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4))
    throw InputError({file.string()}, "cannot write PNG");
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw InputError({file.string()}, "cannot write PNG: " + ec.message());
}

Image read_png(const std::filesystem::path& file) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(file.string().c_str(), &w, &h, &n, 4);
  if (data == nullptr) {
    throw InputError({file.string()},
                     std::string("cannot read image: ") + (stbi_failure_reason() ? stbi_failure_reason() : "?"));
  }
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.assign(data, data + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(data);
  return img;
}

}  // namespace hs::viz
