#include "plot/figure.h"

#include <plplot/plstream.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "core/atomic_file.h"
#include "core/checks.h"
#include "core/error.h"

namespace hrlq::plot {
namespace {

// cmap0 layout: 0 background, 1 axes and text, 2 the colour being drawn,
// 3.. legend entries (each needs its own index while the legend is drawn).
constexpr int kAxisColor = 1;
constexpr int kDrawColor = 2;
constexpr int kFirstLegendColor = 3;
constexpr int kMaxLegendEntries = 48;

// PLplot treats '#' as the start of an escape sequence.
std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '#')
      out += "##";
    else
      out += c;
  }
  return out;
}

const char* Glyph(MarkerShape shape) {
  switch (shape) {
    case MarkerShape::kCircle: return "●";
    case MarkerShape::kSquare: return "■";
    case MarkerShape::kTriangle: return "▲";
    case MarkerShape::kDiamond: return "◆";
    case MarkerShape::kStar: return "★";
    case MarkerShape::kCross: return "✕";
  }
  return "●";
}

int PlStyle(LineStyle s) {
  switch (s) {
    case LineStyle::kSolid: return 1;
    case LineStyle::kDashed: return 3;
    case LineStyle::kDotted: return 2;
  }
  return 1;
}

struct Bounds {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
  bool has_bad = false;  // a value that cannot be drawn (kMaxDrawable)
  double bad = 0;
  void Check(double v) {
    if (!(std::abs(v) <= kMaxDrawable) && !has_bad) has_bad = true, bad = v;
  }
  void X(double v) { Check(v), xmin = std::min(xmin, v), xmax = std::max(xmax, v); }
  void Y(double v) { Check(v), ymin = std::min(ymin, v), ymax = std::max(ymax, v); }
  void Xs(const std::vector<double>& v) {
    for (double d : v) X(d);
  }
  void Ys(const std::vector<double>& v) {
    for (double d : v) Y(d);
  }
};

Bounds DataBounds(const Panel& p) {
  Bounds b;
  for (const Element& e : p.elements) {
    std::visit(
        [&b](const auto& el) {
          using T = std::decay_t<decltype(el)>;
          if constexpr (std::is_same_v<T, Line> || std::is_same_v<T, Polygon> || std::is_same_v<T, Markers>) {
            b.Xs(el.x), b.Ys(el.y);
          } else if constexpr (std::is_same_v<T, Band>) {
            b.Xs(el.x), b.Ys(el.lower), b.Ys(el.upper);
          } else if constexpr (std::is_same_v<T, Arrow>) {
            b.X(el.x0), b.X(el.x1), b.Y(el.y0), b.Y(el.y1);
          } else if constexpr (std::is_same_v<T, Text>) {
            b.X(el.x), b.Y(el.y);
          } else if constexpr (std::is_same_v<T, RefLine>) {
            if (el.horizontal)
              b.Y(el.value);
            else
              b.X(el.value);
          }
        },
        e);
  }
  return b;
}

AxisRange Pad(double lo, double hi) {
  if (!(lo <= hi)) return {0, 1};  // no data
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) return {lo - 0.5, hi + 0.5};
  const double m = 0.05 * (hi - lo);
  return {lo - m, hi + m};
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

std::string ElementProblem(const Element& e) {
  return std::visit(
      [](const auto& el) -> std::string {
        using T = std::decay_t<decltype(el)>;
        if constexpr (std::is_same_v<T, Line> || std::is_same_v<T, Polygon>) {
          if (el.x.size() != el.y.size()) return "x and y differ in size";
          if (!AllFinite(el.x) || !AllFinite(el.y)) return "a value is not finite";
        } else if constexpr (std::is_same_v<T, Markers>) {
          if (el.x.size() != el.y.size()) return "x and y differ in size";
          if (!el.colors.empty() && el.colors.size() != el.x.size()) return "colors differ in size from x";
          if (!AllFinite(el.x) || !AllFinite(el.y)) return "a value is not finite";
        } else if constexpr (std::is_same_v<T, Band>) {
          if (el.x.size() != el.lower.size() || el.x.size() != el.upper.size())
            return "x, lower and upper differ in size";
          if (!AllFinite(el.x) || !AllFinite(el.lower) || !AllFinite(el.upper)) return "a value is not finite";
        } else if constexpr (std::is_same_v<T, Arrow>) {
          if (!std::isfinite(el.x0 + el.x1 + el.y0 + el.y1)) return "a value is not finite";
        } else if constexpr (std::is_same_v<T, Text>) {
          if (!std::isfinite(el.x + el.y)) return "a value is not finite";
        } else if constexpr (std::is_same_v<T, RefLine>) {
          if (!std::isfinite(el.value)) return "a value is not finite";
        }
        return "";
      },
      e);
}

class Drawer {
 public:
  Drawer(plstream& pls) : pls_(pls) {}

  void SetColor(const Color& c, int index = kDrawColor) {
    pls_.scol0a(index, c.r, c.g, c.b, c.alpha);
    pls_.col0(index);
  }

  void Draw(const Line& l) {
    if (l.x.size() < 2) return;
    SetColor(l.color);
    pls_.width(l.width);
    pls_.lsty(PlStyle(l.style));
    pls_.line(static_cast<PLINT>(l.x.size()), l.x.data(), l.y.data());
    pls_.lsty(1);
  }

  void Draw(const Band& b) {
    if (b.x.size() < 2) return;
    std::vector<double> x(b.x), y(b.upper);
    x.insert(x.end(), b.x.rbegin(), b.x.rend());
    y.insert(y.end(), b.lower.rbegin(), b.lower.rend());
    SetColor(b.color);
    pls_.fill(static_cast<PLINT>(x.size()), x.data(), y.data());
  }

  void Draw(const Polygon& p) {
    if (p.x.size() < 3) return;
    SetColor(p.fill);
    pls_.fill(static_cast<PLINT>(p.x.size()), p.x.data(), p.y.data());
    if (p.edge) {
      std::vector<double> x(p.x), y(p.y);
      x.push_back(p.x.front());
      y.push_back(p.y.front());
      SetColor(*p.edge);
      pls_.width(p.edge_width);
      pls_.line(static_cast<PLINT>(x.size()), x.data(), y.data());
    }
  }

  void Draw(const Markers& m, double text_scale) {
    pls_.schr(0, m.size * text_scale);
    const char* g = Glyph(m.shape);
    for (size_t i = 0; i < m.x.size(); ++i) {
      SetColor(m.colors.empty() ? m.color : m.colors[i]);
      pls_.string(1, &m.x[i], &m.y[i], g);
    }
    pls_.schr(0, text_scale);
  }

  void Draw(const Arrow& a, double aspect_y_per_x) {
    const double dx = a.x1 - a.x0, dy = a.y1 - a.y0;
    // Lengths in "x units", so that heads keep their shape when one data unit
    // is not as long on both axes.
    const double dyx = dy / aspect_y_per_x;
    const double len = std::hypot(dx, dyx);
    if (len <= 0) return;
    SetColor(a.color);
    pls_.width(a.width);
    const double head = std::min(len, std::max(a.head_fraction * len, a.min_head));
    const double ux = dx / len, uy = dyx / len;
    const double bx = a.x1 - ux * head, by = a.y1 - uy * head * aspect_y_per_x;
    pls_.join(a.x0, a.y0, bx, by);
    const double hw = 0.45 * head;
    double hx[3] = {a.x1, bx - uy * hw, bx + uy * hw};
    double hy[3] = {a.y1, by + ux * hw * aspect_y_per_x, by - ux * hw * aspect_y_per_x};
    pls_.fill(3, hx, hy);
  }

  void Draw(const Text& t, double text_scale) {
    pls_.schr(0, t.size * text_scale);
    SetColor(t.color);
    pls_.ptex(t.x, t.y, 1, 0, t.justification, Escape(t.text).c_str());
    pls_.schr(0, text_scale);
  }

  void Draw(const RefLine& r, const AxisRange& xr, const AxisRange& yr) {
    SetColor(r.color);
    pls_.width(r.width);
    pls_.lsty(PlStyle(r.style));
    if (r.horizontal)
      pls_.join(xr.min, r.value, xr.max, r.value);
    else
      pls_.join(r.value, yr.min, r.value, yr.max);
    pls_.lsty(1);
  }

 private:
  plstream& pls_;
};

struct LegendEntries {
  std::vector<PLINT> opt, text_colors, box_colors, box_patterns, line_colors, line_styles, symbol_colors,
      symbol_numbers;
  std::vector<PLFLT> box_scales, box_line_widths, line_widths, symbol_scales;
  std::vector<std::string> text, symbols;

  void Add(PLINT kind, const std::string& label, int color_index) {
    opt.push_back(kind);
    text.push_back(Escape(label));
    text_colors.push_back(kAxisColor);
    box_colors.push_back(color_index);
    box_patterns.push_back(0);
    box_scales.push_back(0.8);
    box_line_widths.push_back(1);
    line_colors.push_back(color_index);
    line_styles.push_back(1);
    line_widths.push_back(2);
    symbol_colors.push_back(color_index);
    symbol_scales.push_back(1);
    symbol_numbers.push_back(1);
    symbols.push_back("●");
  }
  size_t size() const { return opt.size(); }
};

LegendEntries CollectLegend(plstream& pls, const Panel& p) {
  LegendEntries L;
  for (const Element& e : p.elements) {
    if (static_cast<int>(L.size()) >= kMaxLegendEntries) break;
    const int idx = kFirstLegendColor + static_cast<int>(L.size());
    auto color = [&](const Color& c) { pls.scol0a(idx, c.r, c.g, c.b, c.alpha); };
    std::visit(
        [&](const auto& el) {
          using T = std::decay_t<decltype(el)>;
          if constexpr (std::is_same_v<T, Line>) {
            if (el.label.empty()) return;
            color(el.color);
            L.Add(PL_LEGEND_LINE, el.label, idx);
            L.line_styles.back() = PlStyle(el.style);
            L.line_widths.back() = std::max(1.5, el.width);
          } else if constexpr (std::is_same_v<T, RefLine>) {
            if (el.label.empty()) return;
            color(el.color);
            L.Add(PL_LEGEND_LINE, el.label, idx);
            L.line_styles.back() = PlStyle(el.style);
            L.line_widths.back() = std::max(1.5, el.width);
          } else if constexpr (std::is_same_v<T, Band>) {
            if (el.label.empty()) return;
            color(el.color);
            L.Add(PL_LEGEND_COLOR_BOX, el.label, idx);
          } else if constexpr (std::is_same_v<T, Polygon>) {
            if (el.label.empty()) return;
            color(el.fill.WithAlpha(std::max(el.fill.alpha, 0.6)));
            L.Add(PL_LEGEND_COLOR_BOX, el.label, idx);
          } else if constexpr (std::is_same_v<T, Markers>) {
            if (el.label.empty()) return;
            color(el.colors.empty() ? el.color : el.colors.front());
            L.Add(PL_LEGEND_SYMBOL, el.label, idx);
            L.symbols.back() = Glyph(el.shape);
            L.symbol_scales.back() = el.size;
          }
        },
        e);
  }
  return L;
}

// fx, fy: the legend's size as fractions of the axes.
LegendPosition EmptiestCorner(const Panel& p, const AxisRange& xr, const AxisRange& yr, double fx_frac,
                              double fy_frac) {
  // Quarters: 0 top left, 1 top right, 2 bottom left, 3 bottom right.
  // Corner boxes of the legend's size, not quarters: a curve through the
  // middle of a quarter does not disqualify its corner.
  int count[4] = {0, 0, 0, 0};
  const double fx = std::clamp(fx_frac, 0.1, 1.0) * (xr.max - xr.min),
               fy = std::clamp(fy_frac, 0.1, 1.0) * (yr.max - yr.min);
  auto add = [&](double x, double y) {
    if (x < xr.min || x > xr.max || y < yr.min || y > yr.max) return;
    const bool left = x <= xr.min + fx, right = x >= xr.max - fx, top = y >= yr.max - fy, bottom = y <= yr.min + fy;
    if (top && left) ++count[0];
    if (top && right) ++count[1];
    if (bottom && left) ++count[2];
    if (bottom && right) ++count[3];
  };
  auto adds = [&](const std::vector<double>& x, const std::vector<double>& y) {
    for (size_t i = 0; i < x.size() && i < y.size(); ++i) add(x[i], y[i]);
  };
  for (const Element& e : p.elements)
    std::visit(
        [&](const auto& el) {
          using T = std::decay_t<decltype(el)>;
          if constexpr (std::is_same_v<T, Line> || std::is_same_v<T, Polygon> || std::is_same_v<T, Markers>) {
            adds(el.x, el.y);
          } else if constexpr (std::is_same_v<T, Band>) {
            adds(el.x, el.lower), adds(el.x, el.upper);
          }
        },
        e);
  const int best = static_cast<int>(std::min_element(count, count + 4) - count);
  constexpr LegendPosition kCorner[4] = {LegendPosition::kTopLeft, LegendPosition::kTopRight,
                                         LegendPosition::kBottomLeft, LegendPosition::kBottomRight};
  return kCorner[best];
}

// The panel's legend entries: how many (at most kMaxLegendEntries) and the
// longest text.
struct LabelStats {
  size_t count = 0, longest = 0;
};
LabelStats Labels(const Panel& p) {
  LabelStats st;
  for (const Element& e : p.elements)
    std::visit(
        [&st](const auto& el) {
          if constexpr (requires { el.label; }) {
            st.count += el.label.empty() ? 0 : 1;
            st.longest = std::max(st.longest, el.label.size());
          }
        },
        e);
  st.count = std::min<size_t>(st.count, kMaxLegendEntries);
  return st;
}

// A legend's estimated size in mm at text height ht_mm (the legend's text is
// 0.85 of it): one column of `rows` entries of `longest` characters.
double LegendWidthMm(size_t longest, double ht_mm) {
  return (0.55 * static_cast<double>(longest) + 5.0) * 0.85 * ht_mm;
}
double LegendHeightMm(size_t rows, double ht_mm) { return (1.6 * static_cast<double>(rows) + 1.0) * 0.85 * ht_mm; }

// kBelow: columns that fit in `width_mm` (1 to 3) and the rows they need.
struct LegendGrid {
  int columns = 1, rows = 0;
};
LegendGrid BelowGrid(const Panel& p, double width_mm, double ht_mm) {
  const LabelStats labels = Labels(p);
  const size_t n = labels.count;
  LegendGrid g;
  if (n == 0) return g;
  // Measured on PLplot's cairo output: a character of legend text is about
  // 0.85 of its height wide (0.75 let a two-column legend of 26-character
  // labels overflow its axes by 6%); the symbol area is 0.06 of the axes'
  // width.
  const double column_mm = (0.85 * static_cast<double>(labels.longest) + 3.5) * 0.85 * ht_mm + 0.06 * width_mm;
  g.columns =
      static_cast<int>(std::clamp(std::floor(width_mm / column_mm), 1.0, std::min(3.0, static_cast<double>(n))));
  g.rows = static_cast<int>((n + static_cast<size_t>(g.columns) - 1) / static_cast<size_t>(g.columns));
  return g;
}

// below: the columns and rows of a kBelow legend (DrawPanel made room for them).
void DrawLegend(plstream& pls, const Panel& p, double text_scale, const AxisRange& xr, const AxisRange& yr,
                const LegendGrid& below) {
  if (p.legend == LegendPosition::kNone) return;
  LegendEntries L = CollectLegend(pls, p);
  if (L.size() == 0) return;
  PLINT position = PL_POSITION_VIEWPORT;
  LegendPosition where = p.legend;
  if (where == LegendPosition::kBest) {
    // The legend's size, estimated from its text, against the axes' size.
    PLFLT def_mm = 0, ht_mm = 0, sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1;
    pls.gchr(def_mm, ht_mm);
    pls.gspa(sx0, sx1, sy0, sy1);
    pls.gvpd(vx0, vx1, vy0, vy1);
    size_t longest = 0;
    for (const auto& t : L.text) longest = std::max(longest, t.size());
    const double w_mm = LegendWidthMm(longest, ht_mm), h_mm = LegendHeightMm(L.size(), ht_mm);
    where = EmptiestCorner(p, xr, yr, w_mm / ((vx1 - vx0) * (sx1 - sx0)), h_mm / ((vy1 - vy0) * (sy1 - sy0)));
  }
  switch (where) {
    case LegendPosition::kTopLeft: position |= PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT; break;
    case LegendPosition::kTopRight: position |= PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT; break;
    case LegendPosition::kBottomLeft: position |= PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_LEFT; break;
    case LegendPosition::kBottomRight: position |= PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_RIGHT; break;
    case LegendPosition::kOutsideRight: position |= PL_POSITION_OUTSIDE | PL_POSITION_RIGHT; break;
    case LegendPosition::kBelow: position |= PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM; break;
    case LegendPosition::kNone:
    case LegendPosition::kBest: break;
  }
  std::vector<const char*> text, symbols;
  for (auto& s : L.text) text.push_back(s.c_str());
  for (auto& s : L.symbols) symbols.push_back(s.c_str());
  const int legend_bg = kFirstLegendColor + static_cast<int>(L.size());
  pls.scol0a(legend_bg, 255, 255, 255, 0.85);
  pls.schr(0, 0.85 * text_scale);
  PLFLT w = 0, h = 0;
  double x_offset = 0.02, y_offset = 0.02;
  PLINT rows = 0, columns = 0;
  if (where == LegendPosition::kBelow) {
    // Under the tick labels and the x label (drawn 2.8 text heights below
    // the axis), in the columns DrawPanel made room for.
    PLFLT def_mm = 0, ht_mm = 0, sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1;
    pls.gchr(def_mm, ht_mm);
    pls.gspa(sx0, sx1, sy0, sy1);
    pls.gvpd(vx0, vx1, vy0, vy1);
    const double axes_h_mm = (vy1 - vy0) * (sy1 - sy0);
    rows = below.rows, columns = below.columns;
    x_offset = 0.0;
    y_offset = (p.x_label.empty() ? 2.6 : 4.3) * ht_mm / 0.85 / axes_h_mm;
  }
  pls.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x_offset, y_offset, 0.06, legend_bg,
             kAxisColor, 1, rows, columns, static_cast<PLINT>(L.size()), L.opt.data(), 0.8, 1.0, 1.8, 0.0,
             L.text_colors.data(), text.data(), L.box_colors.data(), L.box_patterns.data(), L.box_scales.data(),
             L.box_line_widths.data(), L.line_colors.data(), L.line_styles.data(), L.line_widths.data(),
             L.symbol_colors.data(), L.symbol_scales.data(), L.symbol_numbers.data(), symbols.data());
  pls.schr(0, text_scale);
}

// Text broken at spaces into lines that fit `width_mm` at text height
// `ht_mm`; a word longer than a line stays whole. A character is taken as
// 0.65 of the height wide: measured on PLplot's cairo output, a title of
// mixed text averages 0.59 (the margin keeps a line of wider letters inside).
std::vector<std::string> WrapText(const std::string& text, double width_mm, double ht_mm) {
  const size_t fit = static_cast<size_t>(std::max(8.0, std::floor(width_mm / (0.65 * ht_mm))));
  std::vector<std::string> lines;
  std::string line;
  size_t at = 0;
  while (at < text.size()) {
    size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    if (!line.empty() && line.size() + 1 + word.size() > fit) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    at = end + 1;
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

// Draws one panel into the page rectangle [x0, x1] x [y0, y1] (mm).
PanelPlacement DrawPanel(plstream& pls, const Panel& p, const Figure& f, double x0, double x1, double y0, double y1) {
  PLFLT def_mm = 0, ht_mm = 0;
  pls.gchr(def_mm, ht_mm);
  // Room for tick labels and axis labels, and the title.
  double left = x0 + 7.0 * ht_mm, right = x1 - 2.0 * ht_mm;
  double bottom = y0 + 5.0 * ht_mm;
  if (p.right_margin_chars) {
    right = x1 - *p.right_margin_chars * ht_mm;
  } else if (p.legend == LegendPosition::kOutsideRight) {
    right -= std::min(0.45 * (x1 - x0), (0.7 * static_cast<double>(Labels(p).longest) + 6.0) * ht_mm);
  }
  // A title wider than the axes wraps onto further lines, each 1.5 text
  // heights above the last: centred over the axes, no line reaches past
  // their sides into the next panel or off the page.
  const std::vector<std::string> title_lines =
      p.title.empty() ? std::vector<std::string>{} : WrapText(p.title, right - left, ht_mm);
  const double title_extra = title_lines.size() > 1 ? 1.5 * static_cast<double>(title_lines.size() - 1) : 0.0;
  double top = y1 - (p.title.empty() ? 1.5 : 3.0 + title_extra) * ht_mm;
  LegendGrid below;
  double legend_h = 0;  // room under the axes for a kBelow legend, mm
  if (p.legend == LegendPosition::kBelow && Labels(p).count > 0) {
    below = BelowGrid(p, right - left, ht_mm);  // the legend is laid out under the axes, not the whole panel
    legend_h = std::min(0.5 * (y1 - y0), LegendHeightMm(static_cast<size_t>(below.rows), ht_mm) +
                                             (p.x_label.empty() ? 1.0 : 2.0) * ht_mm);
  }
  const AxisRange xr = ResolvedXRange(p), yr = ResolvedYRange(p);
  if (p.equal_aspect) {
    // The axes as large as the data's aspect allows. A legend below takes the
    // room the aspect leaves free first (a wide path leaves rows of it), and
    // shrinks the axes only by what it needs beyond that.
    const double w = right - left, h = top - bottom;
    const double data_aspect = (yr.max - yr.min) / (xr.max - xr.min);
    if (w * data_aspect + legend_h <= h) {
      const double nh = w * data_aspect;
      bottom += legend_h + 0.5 * (h - nh - legend_h), top = bottom + nh;
    } else {
      bottom += legend_h;
      const double nw = (h - legend_h) / data_aspect;
      left += 0.5 * (w - nw), right = left + nw;
    }
  } else {
    bottom += legend_h;
  }
  pls.svpa(left, right, bottom, top);
  pls.wind(xr.min, xr.max, yr.min, yr.max);

  Drawer d(pls);
  d.SetColor(p.background);
  {
    double bx[4] = {xr.min, xr.max, xr.max, xr.min}, by[4] = {yr.min, yr.min, yr.max, yr.max};
    pls.fill(4, bx, by);
  }
  if (p.grid) {  // light, and under the data
    d.SetColor(Color{215, 215, 215});
    pls.width(0.8);
    pls.box("g", 0, 0, p.y_ticks ? "g" : "", 0, 0);
  }
  // Data units of y per data unit of x that are equally long on the page.
  const double y_per_x = ((yr.max - yr.min) / (top - bottom)) / ((xr.max - xr.min) / (right - left));
  for (const Element& e : p.elements) {
    std::visit(
        [&](const auto& el) {
          using T = std::decay_t<decltype(el)>;
          if constexpr (std::is_same_v<T, Markers> || std::is_same_v<T, Text>)
            d.Draw(el, f.text_scale);
          else if constexpr (std::is_same_v<T, Arrow>)
            d.Draw(el, y_per_x);
          else if constexpr (std::is_same_v<T, RefLine>)
            d.Draw(el, xr, yr);
          else
            d.Draw(el);
        },
        e);
  }
  pls.width(1.0);
  pls.col0(kAxisColor);
  pls.box("bcnst", 0, 0, p.y_ticks ? "bcnstv" : "bc", 0, 0);
  if (!p.x_label.empty()) pls.mtex("b", 2.8, 0.5, 0.5, Escape(p.x_label).c_str());
  if (!p.y_label.empty()) pls.mtex("l", 4.2, 0.5, 0.5, Escape(p.y_label).c_str());
  for (size_t k = 0; k < title_lines.size(); ++k)
    pls.mtex("t", 0.9 + 1.5 * static_cast<double>(title_lines.size() - 1 - k), 0.5, 0.5,
             Escape(title_lines[k]).c_str());
  DrawLegend(pls, p, f.text_scale, xr, yr, below);

  PLFLT nx0, nx1, ny0, ny1;
  pls.gvpd(nx0, nx1, ny0, ny1);
  PanelPlacement place;
  place.left_px = nx0 * f.width_px;
  place.right_px = nx1 * f.width_px;
  place.top_px = (1.0 - ny1) * f.height_px;
  place.bottom_px = (1.0 - ny0) * f.height_px;
  place.x_range = xr;
  place.y_range = yr;
  return place;
}

// PLplot's cairo drivers ignore write errors: on a full disk the file they
// leave is empty or cut short. A complete file ends with its format's
// trailer: PNG's IEND chunk, PDF's %%EOF, SVG's </svg>.
bool CompleteFigureFile(const std::string& bytes, const std::string& device) {
  auto tail_has = [&bytes](std::string_view mark, size_t within) {
    const size_t from = bytes.size() > within ? bytes.size() - within : 0;
    return bytes.find(mark, from) != std::string::npos;
  };
  if (device == "pngcairo") return bytes.size() >= 12 && bytes.compare(bytes.size() - 8, 4, "IEND") == 0;
  if (device == "pdfcairo") return tail_has("%%EOF", 16);
  return tail_has("</svg>", 16);
}

std::string DeviceFor(const std::filesystem::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return "pngcairo";
  if (ext == ".pdf") return "pdfcairo";
  if (ext == ".svg") return "svgcairo";
  return "";
}

}  // namespace

AxisRange ResolvedXRange(const Panel& p) {
  if (p.x_range) return *p.x_range;
  const Bounds b = DataBounds(p);
  return Pad(b.xmin, b.xmax);
}

AxisRange ResolvedYRange(const Panel& p) {
  if (p.y_range) return *p.y_range;
  const Bounds b = DataBounds(p);
  return Pad(b.ymin, b.ymax);
}

std::string FigureProblem(const Figure& f) {
  if (f.panels.empty()) return "no panels";
  if (f.rows < 1 || f.cols < 1 || static_cast<size_t>(f.rows * f.cols) < f.panels.size())
    return fmt::format("{} panels do not fit {} x {}", f.panels.size(), f.rows, f.cols);
  if (f.width_px < 16 || f.height_px < 16) return "image smaller than 16 px";
  if (!(f.text_scale > 0)) return "text_scale must be > 0";
  for (size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    if (p.x_range && !(p.x_range->min < p.x_range->max)) return fmt::format("panel {}: empty x range", i);
    if (p.y_range && !(p.y_range->min < p.y_range->max)) return fmt::format("panel {}: empty y range", i);
    for (size_t j = 0; j < p.elements.size(); ++j) {
      const std::string e = ElementProblem(p.elements[j]);
      if (!e.empty()) return fmt::format("panel {} element {}: {}", i, j, e);
    }
  }
  return "";
}

std::string FigureDataProblem(const Figure& f) {
  for (size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    Bounds b = DataBounds(p);
    for (const auto& r : {p.x_range, p.y_range})
      if (r) b.Check(r->min), b.Check(r->max);
    if (b.has_bad)
      return fmt::format("panel {}: the value {} is not a finite number within +-{}", i + 1, CompactNumber(b.bad),
                         CompactNumber(kMaxDrawable));
  }
  return "";
}

namespace {

// The figure drawn for `out`'s format, as the file's bytes (nothing is
// written at `out`); *placements where its panels went.
std::string RenderFigure(const Figure& f, const std::filesystem::path& out,
                         std::vector<PanelPlacement>* placements_out) {
  const std::string data = FigureDataProblem(f);
  if (!data.empty()) throw InputError(out.string(), 0, "", "cannot draw the figure: " + data);
  const std::string problem = FigureProblem(f);
  HRLQ_CHECK(problem.empty(), problem);
  const std::string device = DeviceFor(out);
  if (device.empty()) throw InputError(out.string(), 0, "", "unknown figure format (use .png, .pdf or .svg)");

  // PLplot exits the process when it cannot open its file: check first, by
  // creating the temporary it will write.
  std::error_code ec;
  const std::filesystem::path dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path tmp = dir / fmt::format(".{}.tmp{}{}", out.filename().string(),
                                                      static_cast<long>(::getpid()), out.extension().string());
  {
    std::ofstream probe(tmp);
    if (!probe) throw InputError(out.string(), 0, "", "cannot write here (the folder is missing or read-only)");
  }

  std::vector<PanelPlacement> placements;
  std::string bytes;
  try {
    auto pls = std::make_unique<plstream>();
    pls->sdev(device.c_str());
    pls->sfnam(tmp.string().c_str());
    pls->spage(0, 0, f.width_px, f.height_px, 0, 0);
    pls->scmap0n(kFirstLegendColor + kMaxLegendEntries + 1);
    pls->scolbg(255, 255, 255);
    pls->scol0(kAxisColor, 0, 0, 0);
    pls->init();
    pls->adv(0);
    pls->vpor(0, 1, 0, 1);
    PLFLT px0, px1, py0, py1;
    pls->gspa(px0, px1, py0, py1);
    // PLplot scales text with the page; we want it fixed in pixels.
    const double mm_per_px = (px1 - px0) / f.width_px;
    const double text_px = 11.0 * std::clamp(std::min(f.width_px, f.height_px) / 450.0, 0.6, 1.0);
    pls->schr(text_px * mm_per_px, f.text_scale);
    pls->smaj(0.6 * text_px * mm_per_px, 1.0);
    pls->smin(0.3 * text_px * mm_per_px, 1.0);
    PLFLT def_mm = 0, ht_mm = 0;
    pls->gchr(def_mm, ht_mm);
    double top = py1;
    if (!f.title.empty()) {
      // Wrapped to the page's width (a long title is not clipped), each line
      // 1.5 of its heights below the last.
      pls->col0(kAxisColor);
      pls->schr(0, 1.2 * f.text_scale);
      const std::vector<std::string> lines = WrapText(f.title, 0.96 * (px1 - px0), 1.2 * ht_mm);
      for (size_t k = 0; k < lines.size(); ++k)
        pls->mtex("t", -1.6 - 1.5 * static_cast<double>(k), 0.5, 0.5, Escape(lines[k]).c_str());
      pls->schr(0, f.text_scale);
      top -= (2.6 + 1.8 * static_cast<double>(lines.size() - 1)) * ht_mm;
    }
    const double cell_w = (px1 - px0) / f.cols, cell_h = (top - py0) / f.rows;
    for (size_t i = 0; i < f.panels.size(); ++i) {
      const int r = static_cast<int>(i) / f.cols, c = static_cast<int>(i) % f.cols;
      const double x0 = px0 + c * cell_w, y1 = top - r * cell_h;
      placements.push_back(DrawPanel(*pls, f.panels[i], f, x0, x0 + cell_w, y1 - cell_h, y1));
    }
    pls.reset();  // plend1: flushes and closes the file
    bytes = ReadFileOrThrow(tmp, InputKind::kOwnOutput);
    if (!CompleteFigureFile(bytes, device))
      throw InputError(out.string(), 0, "", "write failed: the figure came out incomplete (is the disk full?)");
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::remove(tmp, ec);
  if (placements_out) *placements_out = std::move(placements);
  return bytes;
}

}  // namespace

std::vector<PanelPlacement> SaveFigure(const Figure& f, const std::filesystem::path& out) {
  std::vector<PanelPlacement> placements;
  const std::string bytes = RenderFigure(f, out, &placements);
  WriteFileAtomic(out, bytes);
  return placements;
}

void SaveFigureFiles(const Figure& f, const std::vector<std::filesystem::path>& outs) {
  std::vector<std::string> bytes;
  for (const auto& out : outs) bytes.push_back(RenderFigure(f, out, nullptr));
  std::vector<std::pair<std::filesystem::path, std::string_view>> files;
  for (size_t i = 0; i < outs.size(); ++i) files.push_back({outs[i], bytes[i]});
  WriteFilesAtomic(files);
}

std::vector<std::filesystem::path> SaveFigureAs(const Figure& figure, const std::filesystem::path& stem,
                                                const std::vector<std::string>& extensions) {
  std::vector<std::filesystem::path> written;
  for (const std::string& ext : extensions) {
    std::filesystem::path p = stem;
    p += ext;
    written.push_back(p);
  }
  SaveFigureFiles(figure, written);
  return written;
}

}  // namespace hrlq::plot
