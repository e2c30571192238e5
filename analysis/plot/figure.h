#pragma once
// Figures as data: a Figure is a grid of Panels, each a list of elements
// drawn in the order given (region, then bands, then lines, then dots, ...).
// SaveFigure draws it with PLplot's cairo driver: PNG for reading, PDF or SVG
// for papers, chosen by the file's extension. No pixel is drawn by hand.
//
// Coordinates are data units. A panel's axis ranges are the data's bounds
// plus a margin unless set; equal_aspect makes one data unit as long on both
// axes (top-down views of paths, arrow fields).
//
// Not thread-safe (PLplot keeps global state): draw figures from one thread.
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "plot/color.h"

namespace hrlq::plot {

enum class LineStyle { kSolid, kDashed, kDotted };

// A polyline through (x[i], y[i]).
struct Line {
  std::vector<double> x, y;
  Color color = kBlack;
  double width = 1.5;  // in PLplot line-width units (about 1 px at 100 dpi)
  LineStyle style = LineStyle::kSolid;
  std::string label;  // legend entry; empty: none
};

// A shaded area between lower[i] and upper[i] over x[i] (a standard-error
// band); draw it before its mean line.
struct Band {
  std::vector<double> x, lower, upper;
  Color color = kGrey.WithAlpha(0.3);
  std::string label;
};

// A filled polygon (closed implicitly), optionally outlined.
struct Polygon {
  std::vector<double> x, y;
  Color fill = kGrey;
  std::optional<Color> edge;
  double edge_width = 1.0;
  std::string label;
};

enum class MarkerShape { kCircle, kSquare, kTriangle, kDiamond, kStar, kCross };

// Markers at (x[i], y[i]), all of one colour, or one colour each when
// `colors` is not empty (then its size equals x's).
struct Markers {
  std::vector<double> x, y;
  Color color = kBlack;
  std::vector<Color> colors;
  MarkerShape shape = MarkerShape::kCircle;
  double size = 1.0;  // relative to the default text height
  std::string label;
};

// An arrow from (x0, y0) to (x1, y1); the head is head_fraction of the
// arrow's length, at least min_head (data units), at most its length.
struct Arrow {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  Color color = kBlack;
  double width = 1.5;
  double head_fraction = 0.3;
  double min_head = 0;
};

// Text at a data point; justification 0 = left, 0.5 = centred, 1 = right.
struct Text {
  double x = 0, y = 0;
  std::string text;
  Color color = kBlack;
  double justification = 0.0;
  double size = 1.0;
};

// A horizontal (or vertical) line across the whole panel, e.g. a threshold.
struct RefLine {
  double value = 0;
  bool horizontal = true;
  Color color = kGrey;
  double width = 1.0;
  LineStyle style = LineStyle::kDashed;
  std::string label;
};

using Element = std::variant<Line, Band, Polygon, Markers, Arrow, Text, RefLine>;

// kBest: the inside corner whose box (the legend's estimated size) holds the
// fewest data points (vertices of lines, polygons, bands, markers). kBelow:
// under the x axis label, in as many columns as the panel's width holds (at
// most 3), the axes shrunk to make room; it covers no data however full the
// panel is.
enum class LegendPosition { kNone, kTopLeft, kTopRight, kBottomLeft, kBottomRight, kOutsideRight, kBest, kBelow };

struct AxisRange {
  double min = 0, max = 1;
};

struct Panel {
  std::string title;
  std::string x_label, y_label;
  std::optional<AxisRange> x_range, y_range;  // unset: from the data, with a margin
  bool equal_aspect = false;
  bool grid = false;
  // false: no ticks or numbers on the y axis (rows of a chart that names its
  // rows in text).
  bool y_ticks = true;
  Color background = kWhite;                         // inside the axes
  LegendPosition legend = LegendPosition::kTopLeft;  // shown only if an element has a label
  // Room right of the axes, in text heights; unset: 2, plus the legend's
  // width for kOutsideRight. Set it equal on stacked panels to align them.
  std::optional<double> right_margin_chars;
  std::vector<Element> elements;

  template <class E>
  Panel& Add(E e) {
    elements.emplace_back(std::move(e));
    return *this;
  }
};

struct Figure {
  // PNG: pixels. PDF and SVG: the same numbers as points, so that a figure
  // keeps its proportions and text sizes in every format.
  int width_px = 800, height_px = 600;
  int rows = 1, cols = 1;  // panels are placed row by row
  std::string title;       // above all panels; may be empty
  std::vector<Panel> panels;
  // Text height is 11 px for figures of 450 px (the smaller side) and
  // more, proportionally less down to 60% for smaller ones; times this.
  double text_scale = 1.0;  // scales every text and marker
};

// The axis ranges a panel will be drawn with (its own, or the data's bounds
// plus 5%; an empty or flat axis gets a unit range). Exposed so that tests and
// callers can map data to pixels.
AxisRange ResolvedXRange(const Panel& panel);
AxisRange ResolvedYRange(const Panel& panel);

// Checks a figure: at least one panel, rows * cols >= panels, sizes >= 16 px,
// element vectors of matching sizes and finite values. Returns the first
// problem, or an empty string.
std::string FigureProblem(const Figure& figure);

// Beyond this magnitude a coordinate cannot be drawn: an axis range computed
// from it overflows or collapses to one double (PLplot then draws nothing).
inline constexpr double kMaxDrawable = 1e12;

// The first coordinate (or explicit axis bound) that is not finite or beyond
// +-kMaxDrawable, as "panel P: ..."; "" if every one can be drawn. The data
// of a figure come from the user's files: SaveFigure checks this before
// drawing and throws an InputError naming the output (exit status 2).
std::string FigureDataProblem(const Figure& figure);

// Where a panel's axes landed in the image: the plotting area in pixels
// (origin top left, y down) and the data ranges at its edges. Maps data to
// pixels (tests check that things are drawn where the data puts them).
struct PanelPlacement {
  double left_px = 0, right_px = 0, top_px = 0, bottom_px = 0;
  AxisRange x_range, y_range;
  double ColumnOf(double x) const {
    return left_px + (x - x_range.min) / (x_range.max - x_range.min) * (right_px - left_px);
  }
  double RowOf(double y) const {
    return bottom_px - (y - y_range.min) / (y_range.max - y_range.min) * (bottom_px - top_px);
  }
};

// Draws the figure into `out` (.png, .pdf or .svg), atomically: a failed draw
// leaves any existing file untouched. Throws InputError(out, ...) for an
// unknown extension or an unwritable place, HRLQ_CHECK on a bad figure.
// Returns each panel's placement, in panel order.
std::vector<PanelPlacement> SaveFigure(const Figure& figure, const std::filesystem::path& out);

// The figure in several files (one per format) as one output: all are drawn
// and written to temporaries before the first replaces its file, so a
// failure on any (a bad value, a full disk) replaces none
// (WriteFilesAtomic).
void SaveFigureFiles(const Figure& figure, const std::vector<std::filesystem::path>& outs);

// SaveFigure to `stem` + each extension (e.g. {".png", ".pdf"}); returns the
// files written.
std::vector<std::filesystem::path> SaveFigureAs(const Figure& figure, const std::filesystem::path& stem,
                                                const std::vector<std::string>& extensions);

}  // namespace hrlq::plot
