// 2D plots for reports: the PNG figures every evaluation command writes (lines, scatter, steps,
// bands, threshold lines, grouped or stacked bars, histograms, notes). Building a plot only records
// plain values (AxesSpec, one per axes); Figure::render() lays them out and draws them with OpenCV,
// anti-aliased, deterministic and without global state. Non-finite values are skipped (a line breaks
// there), empty and constant data still give a readable axes, log-y skips values <= 0.
#pragma once

#include "hs/viz/image.hpp"
#include "hs/viz/palette.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hs::viz {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// A palette colour (0..1 floats) as plot colour.
inline Rgba to_rgba(const Colour& c) {
  const auto q = [](float v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
  return {q(c.r), q(c.g), q(c.b), q(c.a)};
}

/// A categorical colour cycle (matplotlib's ten "tab10" colours); any index, wraps around.
Rgba palette(int i);

/// Round tick values in [lo, hi]: the densest spacing of 1, 2 or 5 times a power of ten that gives at
/// most target_count + 1 ticks. Empty for non-finite input; {lo} when lo == hi.
std::vector<double> nice_ticks(double lo, double hi, int target_count);
/// Ticks for a log axis over [lo, hi], 0 < lo: whole decades (every n-th one if many), with 2 and 5
/// between when fewer than three decades fit, linear nice ticks when not even two of those fit.
std::vector<double> log_ticks(double lo, double hi, int target_count);
/// Labels for the ticks of one axis. Linear axes share one format: "0.25", "1.5k", "20M", "2.5e-4";
/// log axes format each tick on its own: "0.01", "1", "100", "10k", "1e-3".
std::vector<std::string> tick_labels(const std::vector<double>& ticks, bool log_axis = false);

enum class SeriesKind { kLine, kScatter, kStep, kBand, kHLine, kVLine, kBars, kHistogram, kText };

/// One thing drawn in an axes; which fields matter depends on `kind`.
struct Series {
  SeriesKind kind = SeriesKind::kLine;
  std::vector<double> x;   ///< sample x; kVLine: x[0], kText: x[0] the position; kHistogram: bin edges
  std::vector<double> y;   ///< sample y; kHLine: y[0], kText: y[0]; kBand: lower bound; kBars, kHistogram: values
  std::vector<double> y2;  ///< kBand: upper bound
  std::string label;       ///< legend entry; empty: not in the legend
  std::string text;        ///< kText: what is written
  Rgba colour;
  double width = 2.0;   ///< line width [px]
  double radius = 3.0;  ///< scatter marker radius [px]
  double alpha = 1.0;   ///< fill opacity, 0..1
  bool dashed = false;
};

/// Everything one axes shows, as plain values (what Figure::render() draws).
struct AxesSpec {
  std::string title, xlabel, ylabel;
  std::optional<std::pair<double, double>> xlim, ylim;  ///< unset: data range with a 5 % margin
  bool log_y = false;
  std::optional<bool> legend;  ///< unset: shown when any series has a label
  bool grid = true;
  std::vector<Series> series;           ///< in drawing order
  std::vector<std::string> categories;  ///< bar categories at x = 0, 1, ...; set: x ticks are these names
  bool stacked = false;                 ///< kBars series are stacked rather than side by side
  bool touched = false;                 ///< anything set at all; an untouched axes leaves its cell blank
};

/// Builder of one axes. Colour arguments: an index into palette(), or < 0 for the next palette colour
/// (each automatic pick advances the cycle); overloads take an explicit Rgba.
class Axes {
 public:
  Axes& title(std::string text);
  Axes& xlabel(std::string text);
  Axes& ylabel(std::string text);
  /// Fixed limits, without margin (swapped if reversed; ignored if not finite, or <= 0 on a log axis).
  Axes& xlim(double lo, double hi);
  Axes& ylim(double lo, double hi);
  Axes& log_y(bool on = true);
  /// Legend box in the upper right, or in the corner that hides the least data.
  Axes& legend(bool on = true);
  Axes& grid(bool on = true);

  /// x and y have the same length (checked); non-finite points break the line.
  Axes& line(const std::vector<double>& x, const std::vector<double>& y, std::string label = {}, int colour = -1,
             double width = 2.0, bool dashed = false);
  Axes& line(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour,
             double width = 2.0, bool dashed = false);
  Axes& scatter(const std::vector<double>& x, const std::vector<double>& y, std::string label = {}, int colour = -1,
                double radius = 3.0);
  Axes& scatter(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour,
                double radius = 3.0);
  /// Zero-order hold: y[i] holds from x[i] until x[i + 1].
  Axes& step(const std::vector<double>& x, const std::vector<double>& y, std::string label = {}, int colour = -1);
  Axes& step(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour);
  /// A translucent band between lo and hi (same length as x).
  Axes& fill_between(const std::vector<double>& x, const std::vector<double>& lo, const std::vector<double>& hi,
                     std::string label = {}, int colour = -1, double alpha = 0.25);
  Axes& fill_between(const std::vector<double>& x, const std::vector<double>& lo, const std::vector<double>& hi,
                     std::string label, Rgba colour, double alpha = 0.25);
  /// Lines across the whole axes (thresholds, events); their position counts for the automatic range.
  Axes& hline(double y, std::string label = {}, int colour = -1, bool dashed = true);
  Axes& hline(double y, std::string label, Rgba colour, bool dashed = true);
  Axes& vline(double x, std::string label = {}, int colour = -1, bool dashed = true);
  Axes& vline(double x, std::string label, Rgba colour, bool dashed = true);
  /// Bars over categories (at x = 0, 1, ...): one vector of values per series, one value per category
  /// (missing or non-finite values draw no bar), grouped side by side or stacked. `labels` name the
  /// series in the legend. Further calls add series to the same groups.
  Axes& bars(const std::vector<std::string>& categories, const std::vector<std::vector<double>>& values,
             const std::vector<std::string>& labels, bool stacked = false);
  /// The same with a fixed colour per series (an outcome keeps its colour in every figure); series
  /// beyond `colours` take the next palette colour.
  Axes& bars(const std::vector<std::string>& categories, const std::vector<std::vector<double>>& values,
             const std::vector<std::string>& labels, const std::vector<Rgba>& colours, bool stacked = false);
  /// Counts of the finite values in `bins` equal bins over `range` (default: the values' range; the
  /// last bin includes its upper edge, values outside are not counted).
  Axes& histogram(const std::vector<double>& values, int bins, std::string label = {}, int colour = -1,
                  std::optional<std::pair<double, double>> range = {});
  Axes& histogram(const std::vector<double>& values, int bins, std::string label, Rgba colour,
                  std::optional<std::pair<double, double>> range = {});
  /// A note whose left end is at (x, y) in data coordinates.
  Axes& text(double x, double y, std::string text);

  const AxesSpec& spec() const { return spec_; }

 private:
  Rgba pick(int colour);
  Series& add(SeriesKind kind, std::string label, Rgba colour);

  AxesSpec spec_;
  int next_colour_ = 0;
};

/// Pixel rectangle in a rendered figure (x right, y down, top-left corner).
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

/// A grid of axes in one image.
class Figure {
 public:
  Figure(int width = 1000, int height = 700, int rows = 1, int cols = 1);

  Axes& at(int row, int col);  ///< checked
  const Axes& at(int row, int col) const;
  Figure& title(std::string text);  ///< super title above all axes
  /// Multiplies text sizes, margins and line widths (like a higher dpi), e.g. 2 for a 2000 px figure
  /// that should look like a 1000 px one.
  Figure& scale(double factor);

  int width() const { return width_; }
  int height() const { return height_; }

  Image render() const;
  /// Writes render() as a PNG; throws InputError naming the file when it cannot.
  void save(const std::filesystem::path& png) const;
  /// Where the data area of at(row, col) lands in render() (for overlays and tests).
  PixelRect plot_rect(int row, int col) const;

 private:
  int width_, height_, rows_, cols_;
  double scale_ = 1.0;
  std::string title_;
  std::vector<Axes> axes_;
};

}  // namespace hs::viz
