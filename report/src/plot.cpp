#include "breach/report/plot.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace breach::report {
namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class Canvas {
 public:
  Canvas(int w, int h) {
    img_.width = w;
    img_.height = h;
    img_.rgb.assign(static_cast<std::size_t>(3 * w * h), 255);
    if (FT_Init_FreeType(&ft_) == 0 && FT_New_Face(ft_, kFontPath, 0, &face_) == 0) have_font_ = true;
  }
  ~Canvas() {
    if (face_) FT_Done_Face(face_);
    if (ft_) FT_Done_FreeType(ft_);
  }
  meshtool::Image Take() { return std::move(img_); }

  void Blend(int x, int y, const Rgb& c, double a) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height || a <= 0) return;
    auto* p = &img_.rgb[static_cast<std::size_t>(3 * (y * img_.width + x))];
    for (int k = 0; k < 3; ++k)
      p[k] = static_cast<std::uint8_t>(std::lround(p[k] * (1 - a) + 255.0 * c[static_cast<std::size_t>(k)] * a));
  }
  // Anti-aliased thick segment by distance to the segment (fine for plots of this size).
  void Line(double x0, double y0, double x1, double y1, const Rgb& c, double w) {
    const int xa = static_cast<int>(std::floor(std::min(x0, x1) - w)), xb = static_cast<int>(std::ceil(std::max(x0, x1) + w));
    const int ya = static_cast<int>(std::floor(std::min(y0, y1) - w)), yb = static_cast<int>(std::ceil(std::max(y0, y1) + w));
    const double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        const double t = l2 > 0 ? std::clamp(((x - x0) * dx + (y - y0) * dy) / l2, 0.0, 1.0) : 0.0;
        const double d = std::hypot(x - (x0 + t * dx), y - (y0 + t * dy));
        Blend(x, y, c, std::clamp(0.5 * w + 0.5 - d, 0.0, 1.0));
      }
  }
  void Rect(int x0, int y0, int x1, int y1, const Rgb& c, double a) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) Blend(x, y, c, a);
  }
  // Text with its left end at x and baseline at y; anchor 0 = left, 0.5 = centre, 1 = right.
  // rotate draws it upwards (for the y-axis label).
  double Text(const std::string& s, double x, double y, int size_px, const Rgb& c, double anchor = 0.0, bool rotate = false) {
    if (!have_font_) return 0.0;
    FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(size_px));
    double width = 0.0;
    for (unsigned char ch : s)
      if (FT_Load_Char(face_, ch, FT_LOAD_DEFAULT) == 0) width += static_cast<double>(face_->glyph->advance.x) / 64.0;
    double pen = -anchor * width;
    for (unsigned char ch : s) {
      if (FT_Load_Char(face_, ch, FT_LOAD_RENDER) != 0) continue;
      const FT_GlyphSlot g = face_->glyph;
      for (unsigned r = 0; r < g->bitmap.rows; ++r)
        for (unsigned q = 0; q < g->bitmap.width; ++q) {
          const double a = g->bitmap.buffer[r * static_cast<unsigned>(g->bitmap.pitch) + q] / 255.0;
          const double u = pen + g->bitmap_left + q, v = -g->bitmap_top + static_cast<double>(r);
          if (rotate)
            Blend(static_cast<int>(x + v), static_cast<int>(y - u), c, a);
          else
            Blend(static_cast<int>(x + u), static_cast<int>(y + v), c, a);
        }
      pen += static_cast<double>(g->advance.x) / 64.0;
    }
    return width;
  }

 private:
  meshtool::Image img_;
  FT_Library ft_ = nullptr;
  FT_Face face_ = nullptr;
  bool have_font_ = false;
};

// "Nice" tick spacing: 1, 2 or 5 times a power of ten, about n ticks over the range.
double TickStep(double range, int n) {
  const double raw = range / n, p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

std::string Num(double v) {
  char buf[32];
  if (std::abs(v) < 1e-12) v = 0;
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

meshtool::Image RenderPlot(const PlotSpec& s) {
  Canvas cv(s.width_px, s.height_px);
  const int left = 90, right = 30, top = 60, bottom = 70;
  const int pw = s.width_px - left - right, ph = s.height_px - top - bottom;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& se : s.series)
    for (std::size_t i = 0; i < se.x.size(); ++i) {
      if (!std::isfinite(se.x[i]) || !std::isfinite(se.y[i])) continue;
      xmin = std::min(xmin, se.x[i]);
      xmax = std::max(xmax, se.x[i]);
      ymin = std::min(ymin, se.y[i]);
      ymax = std::max(ymax, se.y[i]);
    }
  if (!(xmax > xmin)) xmin = 0, xmax = 1;
  if (s.y_from_zero) ymin = std::min(ymin, 0.0);
  if (!(ymax > ymin)) ymin -= 1, ymax += 1;
  const double ypad = 0.06 * (ymax - ymin);
  ymin -= ypad;
  ymax += ypad;
  auto px = [&](double x) { return left + (x - xmin) / (xmax - xmin) * pw; };
  auto py = [&](double y) { return top + (ymax - y) / (ymax - ymin) * ph; };
  const Rgb grid{0.88, 0.88, 0.88}, black{0, 0, 0};

  // Grid, ticks and labels.
  const double xs = TickStep(xmax - xmin, 10), ys = TickStep(ymax - ymin, 8);
  for (double x = std::ceil(xmin / xs) * xs; x <= xmax + 1e-9 * xs; x += xs) {
    cv.Line(px(x), top, px(x), top + ph, grid, 1.0);
    cv.Text(Num(x), px(x), top + ph + 20, 14, black, 0.5);
  }
  for (double y = std::ceil(ymin / ys) * ys; y <= ymax + 1e-9 * ys; y += ys) {
    cv.Line(left, py(y), left + pw, py(y), grid, 1.0);
    cv.Text(Num(y), left - 8, py(y) + 5, 14, black, 1.0);
  }
  if (ymin < 0 && ymax > 0) cv.Line(left, py(0), left + pw, py(0), Rgb{0.4, 0.4, 0.4}, 1.2);

  // Filled areas under a series.
  for (const auto& f : s.fills) {
    if (f.series >= s.series.size()) continue;
    const auto& se = s.series[f.series];
    for (int X = static_cast<int>(std::ceil(px(std::max(f.x0, xmin)))); X <= static_cast<int>(px(std::min(f.x1, xmax))); ++X) {
      const double x = xmin + (X - left) * (xmax - xmin) / pw;
      double y = 0.0;
      for (std::size_t i = 0; i + 1 < se.x.size(); ++i)
        if (x >= se.x[i] && x <= se.x[i + 1]) {
          y = se.y[i] + (se.y[i + 1] - se.y[i]) * (x - se.x[i]) / (se.x[i + 1] - se.x[i]);
          break;
        }
      const int y0 = static_cast<int>(std::lround(py(0.0))), y1 = static_cast<int>(std::lround(py(y)));
      cv.Rect(X, std::min(y0, y1), X, std::max(y0, y1), f.colour, f.alpha);
    }
  }
  for (const auto& v : s.vlines) {
    if (v.x < xmin || v.x > xmax) continue;
    for (double y = top; y < top + ph; y += 12) cv.Line(px(v.x), y, px(v.x), std::min<double>(y + 7, top + ph), v.colour, 1.5);
    cv.Text(v.label, px(v.x) + 5, top + ph - 10, 13, v.colour);  // at the bottom, clear of the legend
  }
  for (const auto& se : s.series) {
    double dash = 0.0;
    for (std::size_t i = 0; i + 1 < se.x.size(); ++i) {
      if (!std::isfinite(se.y[i]) || !std::isfinite(se.y[i + 1])) continue;
      const double x0 = px(se.x[i]), y0 = py(std::clamp(se.y[i], ymin, ymax)), x1 = px(se.x[i + 1]), y1 = py(std::clamp(se.y[i + 1], ymin, ymax));
      if (se.dashed) {
        const double len = std::hypot(x1 - x0, y1 - y0);
        for (double t = 0; t < len; t += 4) {
          const bool on = std::fmod(dash + t, 16.0) < 9.0;
          const double t1 = std::min(len, t + 4);
          if (on) cv.Line(x0 + (x1 - x0) * t / len, y0 + (y1 - y0) * t / len, x0 + (x1 - x0) * t1 / len, y0 + (y1 - y0) * t1 / len, se.colour, se.width_px);
        }
        dash += len;
      } else {
        cv.Line(x0, y0, x1, y1, se.colour, se.width_px);
      }
    }
    if (se.markers)
      for (std::size_t i = 0; i < se.x.size(); ++i) cv.Line(px(se.x[i]), py(se.y[i]), px(se.x[i]), py(se.y[i]), se.colour, 6.0);
  }
  // Frame, titles, legend, notes.
  cv.Line(left, top, left + pw, top, black, 1.2);
  cv.Line(left, top + ph, left + pw, top + ph, black, 1.2);
  cv.Line(left, top, left, top + ph, black, 1.2);
  cv.Line(left + pw, top, left + pw, top + ph, black, 1.2);
  cv.Text(s.title, s.width_px / 2.0, 35, 20, black, 0.5);
  cv.Text(s.x_label, left + pw / 2.0, s.height_px - 22, 16, black, 0.5);
  cv.Text(s.y_label, 28, top + ph / 2.0, 16, black, 0.5, true);
  int ly = top + 22;
  for (const auto& se : s.series) {
    if (se.label.empty()) continue;
    cv.Line(left + pw - 320, ly - 5, left + pw - 290, ly - 5, se.colour, se.width_px);
    cv.Text(se.label, left + pw - 282, ly, 14, black);
    ly += 22;
  }
  for (const auto& f : s.fills) {
    if (f.label.empty()) continue;
    cv.Rect(left + pw - 320, ly - 12, left + pw - 290, ly, f.colour, f.alpha * 2);
    cv.Text(f.label, left + pw - 282, ly, 14, black);
    ly += 22;
  }
  int ny = top + 22;
  for (const auto& n : s.notes) {
    cv.Text(n, left + 12, ny, 14, black);
    ny += 20;
  }
  return cv.Take();
}

meshtool::Image ComposeGrid(const std::vector<meshtool::Image>& tiles, int columns) {
  meshtool::Image out;
  if (tiles.empty() || columns < 1) return out;
  int cw = 0, ch = 0;
  for (const auto& t : tiles) {
    cw = std::max(cw, t.width);
    ch = std::max(ch, t.height);
  }
  const int cols = std::min<int>(columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  out.width = cols * cw;
  out.height = rows * ch;
  out.rgb.assign(static_cast<std::size_t>(3 * out.width * out.height), 255);
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const auto& t = tiles[k];
    const int x0 = static_cast<int>(k) % cols * cw, y0 = static_cast<int>(k) / cols * ch;
    for (int y = 0; y < t.height; ++y)
      std::copy_n(&t.rgb[static_cast<std::size_t>(3 * y * t.width)], 3 * t.width, &out.rgb[static_cast<std::size_t>(3 * ((y0 + y) * out.width + x0))]);
  }
  return out;
}

}  // namespace breach::report
