// The ground plane z = 0 covered by a texture laid like a map and mirrored into an endless
// field (the paper's tiling of photo tiles mirrored in x and y).
//
// Texel (row i, col j) covers north x in [-(i+1) s, -i s] and east y in [j s, (j+1) s], with
// s = metres_per_texel: texel (0,0)'s corner is at the world origin, columns run east, rows
// run south. Outside that rectangle the texture repeats mirrored (period two tiles in each
// direction), so neighbouring tiles meet at equal texels and there is no seam.
#pragma once

#include <cstdint>
#include <vector>

namespace snaphover {

// An 8-bit image, row-major, channels 1 (gray) or 3 (RGB), top row first.
struct Texture {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> texels;

  // Throws std::invalid_argument for an empty image, a bad channel count or size mismatch.
  void validate() const;
};

class Ground {
 public:
  static constexpr double kDefaultMetresPerTexel = 0.002;  // m (docs/model.md § Camera and renderer)

  explicit Ground(Texture texture, double metres_per_texel = kDefaultMetresPerTexel);

  // The core reads no image files (OpenCV's image codecs, which it used, brought GDAL and its
  // libraries into every process): decode the file with the library of your choice and pass a
  // Texture. Python does so in snaphover/_images.py (Pillow) for Ground.from_image(path) and
  // Ground.default(). With OpenCV, an 8-bit file, continuous Mat:
  //   cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  //   if (m.channels() > 1) cv::cvtColor(m, m, m.channels() == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB);
  //   Ground ground(Texture{m.cols, m.rows, m.channels(), {m.data, m.data + m.total() * m.elemSize()}});
  // Lays equal-sized tiles (row-major, grid_rows x grid_cols) side by side into one texture.
  static Ground from_tiles(const std::vector<Texture>& tiles, int grid_rows, int grid_cols,
                           double metres_per_texel = kDefaultMetresPerTexel);

  const Texture& texture() const { return texture_; }
  double metres_per_texel() const { return metres_per_texel_; }
  double tile_north() const { return texture_.height * metres_per_texel_; }  // m along x
  double tile_east() const { return texture_.width * metres_per_texel_; }    // m along y

 private:
  Texture texture_;
  double metres_per_texel_;
};

}  // namespace snaphover
