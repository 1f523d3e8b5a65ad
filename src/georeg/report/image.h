#pragma once
// An 8-bit RGB raster and the few drawing primitives the report's figures
// need (lines, disks, crosses, rectangles, 5×7 bitmap text). Pixel (0, 0) is
// the top-left corner; coordinates outside the image are clipped.
#include <cstdint>
#include <string_view>
#include <vector>

namespace georeg::report {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return w_; }
  int height() const { return h_; }
  bool empty() const { return w_ == 0 || h_ == 0; }
  /// Interleaved RGB, row by row from the top.
  const std::vector<std::uint8_t>& rgb() const { return px_; }

  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
  /// Blends c over the pixel with opacity alpha in [0, 1].
  void blend(int x, int y, Rgb c, double alpha);
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);  ///< inclusive corners
  void rect(int x0, int y0, int x1, int y1, Rgb c);       ///< outline
  /// Straight line of `width` pixels (Bresenham with a square pen).
  void line(double x0, double y0, double x1, double y1, Rgb c, int width = 1);
  void disk(double cx, double cy, double radius, Rgb c);
  void cross(double cx, double cy, int half, Rgb c, int width = 2);

 private:
  int w_ = 0, h_ = 0;
  std::vector<std::uint8_t> px_;
};

/// Text in a 5×7 bitmap font (capital letters, digits, common punctuation;
/// lower case is drawn as upper case, other characters as a box), each glyph
/// 6·scale pixels wide, 8·scale high, its top-left corner at (x, y).
void draw_text(Image& img, int x, int y, std::string_view text, Rgb c, int scale = 1);
int text_width(std::string_view text, int scale = 1);
constexpr int text_height(int scale = 1) { return 8 * scale; }

}  // namespace georeg::report
