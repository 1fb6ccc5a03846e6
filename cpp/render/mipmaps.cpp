// The texture's mip pyramid, as glGenerateMipmap builds it (rasteriser.hpp).
#include <algorithm>
#include <cmath>

#include "render/rasteriser.hpp"

namespace snaphover {

namespace {

// x + (y - x) w / 256 in 8-bit fixed point, rounded: llvmpipe's filtering arithmetic for 8-bit
// texels (its 8-bit sampling path, which the blit of glGenerateMipmap takes).
inline int lerp8(int x, int y, int w) { return x + (((y - x) * w + 128) >> 8); }

// Level k + 1 from level k: each new texel is the source sampled bilinearly (clamped to the
// edge) at the new texel's centre, horizontally then vertically, in 8-bit fixed point. For even
// sides the centre is the corner of four texels (weights 1/2): ((a + b + 1) / 2 + (c + d + 1) / 2
// + 1) / 2 in integers, which matches the levels llvmpipe's glGenerateMipmap makes byte for byte.
MipLevel half(const MipLevel& source) {
  MipLevel out;
  out.width = std::max(1, source.width / 2);
  out.height = std::max(1, source.height / 2);
  out.rgba.resize(std::size_t(out.width) * out.height * 4);
  auto texel = [&source](int row, int col, int channel) {
    row = std::clamp(row, 0, source.height - 1);
    col = std::clamp(col, 0, source.width - 1);
    return int(source.rgba[(std::size_t(row) * source.width + col) * 4 + channel]);
  };
  // Source position of each new texel's centre as llvmpipe's 8-bit path takes it: the
  // normalised coordinate s = (k + 1/2) / to, in float, to 8 fractional bits of source texels,
  // U = round(s from 256) - 128 (half a texel): first texel U >> 8, weight U & 255.
  auto position = [](int k, int from, int to, int& first, int& weight) {
    const float s = (float(k) + 0.5f) / float(to);
    const long fixed = std::lrint(double(s * float(from) * 256.0f)) - 128;
    first = int(fixed >> 8);
    weight = int(fixed & 255);
  };
  for (int i = 0; i < out.height; ++i) {
    int r0, wv;
    position(i, source.height, out.height, r0, wv);
    for (int j = 0; j < out.width; ++j) {
      int c0, wu;
      position(j, source.width, out.width, c0, wu);
      for (int ch = 0; ch < 4; ++ch) {
        const int top = lerp8(texel(r0, c0, ch), texel(r0, c0 + 1, ch), wu);
        const int bottom = lerp8(texel(r0 + 1, c0, ch), texel(r0 + 1, c0 + 1, ch), wu);
        out.rgba[(std::size_t(i) * out.width + j) * 4 + ch] = std::uint8_t(lerp8(top, bottom, wv));
      }
    }
  }
  return out;
}

}  // namespace

std::vector<MipLevel> build_mipmaps(const Texture& texture) {
  texture.validate();
  std::vector<MipLevel> levels(1);
  MipLevel& base = levels[0];
  base.width = texture.width;
  base.height = texture.height;
  base.rgba.assign(std::size_t(texture.width) * texture.height * 4, 255);
  for (std::size_t i = 0, n = std::size_t(texture.width) * texture.height; i < n; ++i)
    for (int k = 0; k < 3; ++k) base.rgba[4 * i + k] = texture.texels[i * texture.channels + (texture.channels == 1 ? 0 : k)];
  while (levels.back().width > 1 || levels.back().height > 1) levels.push_back(half(levels.back()));
  return levels;
}

}  // namespace snaphover
