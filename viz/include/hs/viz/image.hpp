// RGBA8 images and PNG files: what snapshots, screenshots and plots are made of.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace hs::viz {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< row-major, top row first, 4 bytes per pixel

  Image() = default;
  Image(int w, int h, std::uint32_t fill_rgba = 0x000000ffu);
  std::uint8_t* pixel(int x, int y) { return rgba.data() + 4 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * width + x);
  }
  bool empty() const { return width == 0 || height == 0; }
  void flip_vertical();  ///< GL reads bottom row first
};

/// Writes a PNG (through a temporary file); throws InputError naming the file on failure.
void write_png(const std::filesystem::path& file, const Image& image);
/// Reads a PNG as RGBA; throws InputError naming the file on failure.
Image read_png(const std::filesystem::path& file);

}  // namespace hs::viz
