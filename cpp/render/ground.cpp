#include "render/ground.hpp"

#include <cstring>
#include <utility>

#include "common/check.hpp"

namespace snaphover {

namespace {
constexpr int kMaxTextureSide = 16384;  // llvmpipe's largest 2D texture
}

void Texture::validate() const {
  if (width <= 0 || height <= 0) fail("texture must not be empty, got ", height, " x ", width);
  if (width > kMaxTextureSide || height > kMaxTextureSide)
    fail("texture sides must be at most ", kMaxTextureSide, ", got ", height, " x ", width);
  if (channels != 1 && channels != 3) fail("texture must have 1 or 3 channels, got ", channels);
  const std::size_t expected = std::size_t(width) * height * channels;
  if (texels.size() != expected)
    fail("texture holds ", texels.size(), " bytes, expected ", expected, " for ", height, " x ",
         width, " x ", channels);
}

Ground::Ground(Texture texture, double metres_per_texel)
    : texture_(std::move(texture)), metres_per_texel_(metres_per_texel) {
  texture_.validate();
  require_positive(metres_per_texel, "metres_per_texel");
}

Ground Ground::from_tiles(const std::vector<Texture>& tiles, int grid_rows, int grid_cols,
                          double metres_per_texel) {
  if (grid_rows <= 0 || grid_cols <= 0) fail("grid must be positive, got (", grid_rows, ", ", grid_cols, ")");
  if (tiles.size() != std::size_t(grid_rows) * grid_cols)
    fail("grid (", grid_rows, ", ", grid_cols, ") needs ", std::size_t(grid_rows) * grid_cols, " tiles, got ", tiles.size());
  const Texture& first = tiles.front();
  first.validate();
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    tiles[k].validate();
    if (tiles[k].width != first.width || tiles[k].height != first.height || tiles[k].channels != first.channels)
      fail("tile ", k, " is ", tiles[k].height, " x ", tiles[k].width, " x ", tiles[k].channels,
           ", expected ", first.height, " x ", first.width, " x ", first.channels, " like tile 0");
  }
  Texture texture;
  texture.width = first.width * grid_cols;
  texture.height = first.height * grid_rows;
  texture.channels = first.channels;
  if (texture.width > kMaxTextureSide || texture.height > kMaxTextureSide)
    fail("tiled texture sides must be at most ", kMaxTextureSide, ", got ", texture.height, " x ", texture.width);
  texture.texels.resize(std::size_t(texture.width) * texture.height * texture.channels);
  const std::size_t tile_row_bytes = std::size_t(first.width) * first.channels;
  const std::size_t row_bytes = std::size_t(texture.width) * texture.channels;
  for (int gr = 0; gr < grid_rows; ++gr)
    for (int gc = 0; gc < grid_cols; ++gc) {
      const Texture& tile = tiles[std::size_t(gr) * grid_cols + gc];
      for (int r = 0; r < first.height; ++r)
        std::memcpy(&texture.texels[(std::size_t(gr) * first.height + r) * row_bytes + gc * tile_row_bytes],
                    &tile.texels[std::size_t(r) * tile_row_bytes], tile_row_bytes);
    }
  return Ground(std::move(texture), metres_per_texel);
}

}  // namespace snaphover
