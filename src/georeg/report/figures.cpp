#include "georeg/report/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace georeg::report {
namespace {

constexpr Rgb kBlack{0, 0, 0}, kGrid{225, 225, 225}, kAxis{90, 90, 90}, kNoData{238, 238, 238};

std::string figure_number(double v, int decimals) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// A "nice" step (1, 2 or 5 × 10^k) giving about `target` intervals over `span`.
double figure_nice_step(double span, int target) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

int figure_decimals(double step) { return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9)); }

void figure_legend(Image& img, int x, int y, const std::string& name, Rgb c) {
  img.fill_rect(x, y, x + 11, y + 7, c);
  draw_text(img, x + 16, y, name, kBlack);
}

}  // namespace

Rgb height_colour(double s) {
  // Anchors of a perceptually ordered ramp (dark blue, blue, teal, green, yellow).
  static constexpr double kAnchors[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double x = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(static_cast<int>(x), 3);
  const double f = x - i;
  const auto ch = [&](int k) {
    return static_cast<std::uint8_t>(std::lround(kAnchors[i][k] + f * (kAnchors[i + 1][k] - kAnchors[i][k])));
  };
  return {ch(0), ch(1), ch(2)};
}

Image error_over_time(const std::vector<Series>& series, const std::string& title, const FigureConfig& cfg) {
  Image img(cfg.plot_width_px, cfg.plot_height_px);
  const int left = 64, right = 16, top = 44, bottom = 34;
  const int x0 = left, x1 = img.width() - right, y0 = top, y1 = img.height() - bottom;
  draw_text(img, left, 6, title, kBlack, 2);
  // Legend in the title row.
  int lx = left;
  for (const Series& s : series) {
    bool any = false;
    for (double v : s.value) any = any || (std::isfinite(v) && v > 0.0);
    const std::string name = any ? s.name : s.name + " (none)";
    figure_legend(img, lx, 28, name, s.colour);
    lx += 26 + text_width(name);
  }

  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  double v_min = t_min, v_max = -t_min;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.t.size() && i < s.value.size(); ++i) {
      if (!std::isfinite(s.t[i]) || !std::isfinite(s.value[i]) || !(s.value[i] > 0.0)) continue;
      t_min = std::min(t_min, s.t[i]);
      t_max = std::max(t_max, s.t[i]);
      v_min = std::min(v_min, s.value[i]);
      v_max = std::max(v_max, s.value[i]);
    }
  img.rect(x0, y0, x1, y1, kAxis);
  if (!(t_max > t_min)) {
    draw_text(img, x0 + 10, (y0 + y1) / 2, "NO DATA", kAxis, 2);
    return img;
  }
  const int d_lo = static_cast<int>(std::floor(std::log10(std::max(v_min, 1e-3))));
  const int d_hi = std::max(d_lo + 1, static_cast<int>(std::ceil(std::log10(v_max))));
  const auto px = [&](double t) { return x0 + (t - t_min) / (t_max - t_min) * (x1 - x0); };
  const auto py = [&](double v) {
    const double l = std::log10(std::max(v, std::pow(10.0, d_lo)));
    return y1 - (l - d_lo) / (d_hi - d_lo) * (y1 - y0);
  };
  // Decade grid and labels (1, 2, 5 in between as faint lines).
  for (int d = d_lo; d <= d_hi; ++d) {
    const double v = std::pow(10.0, d);
    const int y = static_cast<int>(std::lround(py(v)));
    img.line(x0 + 1, y, x1 - 1, y, kGrid);
    const std::string lab = figure_number(v, std::max(0, -d));
    draw_text(img, x0 - 6 - text_width(lab), y - 3, lab, kBlack);
    for (double m : {2.0, 5.0})
      if (d < d_hi) {
        const int ym = static_cast<int>(std::lround(py(m * v)));
        for (int x = x0 + 1; x < x1; x += 4) img.set(x, ym, kGrid);
      }
  }
  const double step = figure_nice_step(t_max - t_min, 10);
  for (double t = std::ceil(t_min / step) * step; t <= t_max + 1e-9; t += step) {
    const int x = static_cast<int>(std::lround(px(t)));
    img.line(x, y0 + 1, x, y1 - 1, kGrid);
    const std::string lab = figure_number(t, figure_decimals(step));
    draw_text(img, x - text_width(lab) / 2, y1 + 6, lab, kBlack);
  }
  draw_text(img, x1 - text_width("TIME [S]"), y1 + 20, "TIME [S]", kAxis);
  draw_text(img, 4, y0 - 12, "ERROR [M]", kAxis);
  img.rect(x0, y0, x1, y1, kAxis);

  for (const Series& s : series) {
    // Median spacing: a gap of more than 5 of them (drop-outs) breaks the line.
    std::vector<double> dts;
    for (std::size_t i = 1; i < s.t.size(); ++i) dts.push_back(s.t[i] - s.t[i - 1]);
    double gap = std::numeric_limits<double>::infinity();
    if (!dts.empty()) {
      std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2), dts.end());
      gap = 5.0 * std::max(dts[dts.size() / 2], 1e-6);
    }
    bool have_prev = false;
    double pt = 0.0, pv = 0.0;
    for (std::size_t i = 0; i < s.t.size() && i < s.value.size(); ++i) {
      const double t = s.t[i], v = s.value[i];
      if (!std::isfinite(t) || !std::isfinite(v) || !(v > 0.0)) {
        have_prev = false;
        continue;
      }
      if (s.markers) {
        img.disk(px(t), py(v), 3.5, s.colour);
      } else if (have_prev && t - pt <= gap) {
        img.line(px(pt), py(pv), px(t), py(v), s.colour, 2);
      }
      have_prev = true;
      pt = t;
      pv = v;
    }
  }
  return img;
}

Image timing_chart(const std::vector<std::pair<std::string, double>>& stages, const FigureConfig& cfg) {
  const int row = 22, top = 36;
  Image img(cfg.plot_width_px, top + row * static_cast<int>(std::max<std::size_t>(stages.size(), 1)) + 16);
  draw_text(img, 10, 8, "TIME PER STAGE [S]", kBlack, 2);
  if (stages.empty()) {
    draw_text(img, 10, top + 4, "NO STAGE TIMINGS (SUMMARY.JSON)", kAxis);
    return img;
  }
  int label_w = 0;
  double total = 0.0, max_s = 0.0;
  for (const auto& [name, s] : stages) {
    label_w = std::max(label_w, text_width(name));
    total += std::max(0.0, s);
    max_s = std::max(max_s, s);
  }
  const int bx0 = 16 + label_w + 8, bx1 = img.width() - 110;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const auto& [name, s] = stages[i];
    const int y = top + static_cast<int>(i) * row;
    draw_text(img, 16, y + 5, name, kBlack);
    const int w = max_s > 0.0 ? static_cast<int>(std::lround(std::max(0.0, s) / max_s * (bx1 - bx0))) : 0;
    img.fill_rect(bx0, y + 2, bx0 + std::max(w, 1), y + row - 6, Rgb{70, 110, 180});
    const std::string lab =
        figure_number(s, s < 10.0 ? 2 : 1) + " (" + figure_number(total > 0 ? 100.0 * s / total : 0.0, 0) + "%)";
    draw_text(img, bx0 + w + 6, y + 5, lab, kBlack);
  }
  return img;
}

Image top_down(const TopDownInputs& in, const FigureConfig& cfg, Eigen::Vector4d* extent_world) {
  Eigen::AlignedBox2d box;
  for (const auto& p : in.trajectory) box.extend(p);
  for (const auto& p : in.accepted) box.extend(p);
  for (const auto& p : in.rejected) box.extend(p);
  if (box.isEmpty())
    for (const auto& l : in.points)
      for (const auto& p : l.xy) box.extend(p);
  if (box.isEmpty()) box.extend(Eigen::Vector2d::Zero());
  box.min() -= Eigen::Vector2d::Constant(cfg.topdown_margin_m);
  box.max() += Eigen::Vector2d::Constant(cfg.topdown_margin_m + 1e-6);
  const double side = box.sizes().maxCoeff();
  const double pix = side / cfg.topdown_size_px;
  const int w = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / pix)));
  const int h = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / pix)));
  const int legend_h = 24;
  Image img(w, h + legend_h, kNoData);
  if (extent_world) *extent_world = Eigen::Vector4d(box.min().x(), box.min().y(), box.min().x() + w * pix,
                                                    box.min().y() + h * pix);
  const auto to_px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() - box.min().x()) / pix, legend_h + (box.min().y() + h * pix - p.y()) / pix);
  };

  // Height map: the cell under each pixel centre, coloured between the 2nd and
  // 98th percentile of the visible heights.
  double h_lo = 0.0, h_hi = 1.0;
  if (in.height_map && !in.height_map->empty()) {
    const model::HeightMap& hm = *in.height_map;
    std::vector<float> heights(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                               std::numeric_limits<float>::quiet_NaN());
    std::vector<float> visible;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double wx = box.min().x() + (x + 0.5) * pix, wy = box.min().y() + (h - y - 0.5) * pix;
        const float z = hm.height_at(wx - in.model_origin.x(), wy - in.model_origin.y());
        heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = z;
        if (std::isfinite(z)) visible.push_back(z);
      }
    if (!visible.empty()) {
      std::sort(visible.begin(), visible.end());
      h_lo = visible[visible.size() * 2 / 100];
      h_hi = visible[std::min(visible.size() - 1, visible.size() * 98 / 100)];
      if (!(h_hi > h_lo)) h_hi = h_lo + 1.0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const float z = heights[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          if (std::isfinite(z)) img.set(x, legend_h + y, height_colour((z - h_lo) / (h_hi - h_lo)));
        }
    }
  }
  for (const TopDownLayer& l : in.points)
    for (const auto& p : l.xy) {
      const Eigen::Vector2d q = to_px(p);
      img.set(static_cast<int>(q.x()), static_cast<int>(q.y()), l.colour);
    }
  for (std::size_t i = 1; i < in.trajectory.size(); ++i) {
    const Eigen::Vector2d a = to_px(in.trajectory[i - 1]), b = to_px(in.trajectory[i]);
    img.line(a.x(), a.y(), b.x(), b.y(), kBlack, 2);
  }
  for (const auto& p : in.accepted) {
    const Eigen::Vector2d q = to_px(p);
    img.disk(q.x(), q.y(), 6.0, kBlack);
    img.disk(q.x(), q.y(), 4.5, Rgb{40, 200, 60});
  }
  for (const auto& p : in.rejected) {
    const Eigen::Vector2d q = to_px(p);
    img.cross(q.x(), q.y(), 5, Rgb{220, 30, 30}, 3);
  }

  // Legend row, scale bar, height range.
  img.fill_rect(0, 0, w - 1, legend_h - 1, Rgb{255, 255, 255});
  int lx = 6;
  for (const TopDownLayer& l : in.points) {
    figure_legend(img, lx, 8, l.name, l.colour);
    lx += 26 + text_width(l.name);
  }
  figure_legend(img, lx, 8, "TRAJECTORY", kBlack);
  lx += 26 + text_width("TRAJECTORY");
  img.disk(lx + 5, 11, 5.0, Rgb{40, 200, 60});
  draw_text(img, lx + 14, 8, "ACCEPTED", kBlack);
  lx += 26 + text_width("ACCEPTED");
  img.cross(lx + 5, 11, 4, Rgb{220, 30, 30}, 2);
  draw_text(img, lx + 14, 8, "REJECTED", kBlack);
  const double bar_m = figure_nice_step(0.12 * w * pix, 1);
  const int bar_px = static_cast<int>(std::lround(bar_m / pix));
  const int by = legend_h + h - 14;
  img.fill_rect(8, by - 2, 16 + bar_px + text_width(figure_number(bar_m, 0) + " M") + 6, by + 10, Rgb{255, 255, 255});
  img.fill_rect(12, by + 2, 12 + bar_px, by + 5, kBlack);
  draw_text(img, 18 + bar_px, by, figure_number(bar_m, bar_m < 1 ? 1 : 0) + " M", kBlack);
  if (in.height_map) {
    const int cw = 120, cx = w - cw - 60, cy = legend_h + h - 16;
    img.fill_rect(cx - 50, cy - 4, w - 2, cy + 12, Rgb{255, 255, 255});
    for (int x = 0; x < cw; ++x) img.line(cx + x, cy, cx + x, cy + 8, height_colour(static_cast<double>(x) / cw));
    const std::string lo = figure_number(h_lo, 0), hi = figure_number(h_hi, 0) + " M";
    draw_text(img, cx - 4 - text_width(lo), cy + 1, lo, kBlack);
    draw_text(img, cx + cw + 4, cy + 1, hi, kBlack);
  }
  draw_text(img, w - 12, legend_h + 4, "N", kBlack);
  return img;
}

}  // namespace georeg::report
