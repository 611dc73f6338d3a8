#include "hs/viz/plot.hpp"

#include "hs/common/error.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <utility>

namespace hs::viz {

namespace {

// Everything is drawn at twice the output size and averaged down: smoother Hershey text than
// LINE_AA alone, and line widths in half pixels.
constexpr int kSuper = 2;
constexpr int kShift = 4;  // fractional bits of the coordinates handed to OpenCV
constexpr double kFixed = kSuper * (1 << kShift);
constexpr double kHersheyCap = 21.5;  // cap height of the Hershey fonts at fontScale 1 [px]
constexpr double kMargin = 0.05;      // automatic ranges leave 5 % of the span on each side
constexpr double kSin45 = 0.70710678118654752;

constexpr std::array<Rgba, 10> kTab10{{{31, 119, 180},
                                       {255, 127, 14},
                                       {44, 160, 44},
                                       {214, 39, 40},
                                       {148, 103, 189},
                                       {140, 86, 75},
                                       {227, 119, 194},
                                       {127, 127, 127},
                                       {188, 189, 34},
                                       {23, 190, 207}}};

constexpr Rgba kWhite{255, 255, 255};
constexpr Rgba kAxisColour{45, 45, 45};
constexpr Rgba kTextColour{40, 40, 40};
constexpr Rgba kTitleColour{15, 15, 15};
constexpr Rgba kGridColour{233, 233, 233};
constexpr Rgba kMutedColour{150, 150, 150};
constexpr Rgba kLegendEdge{205, 205, 205};

// ---- numbers ---------------------------------------------------------------------------------

double pow10i(int e) {
  return std::pow(10.0, e);
}

// n * 10^e, dividing for negative e so that e.g. 3 * 0.1 comes out as the double nearest 0.3.
double scaled(double n, int e) {
  return e >= 0 ? n * pow10i(e) : n / pow10i(-e);
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);  // no "-0.0"
  return s;
}

// Fewest decimals (up to max_decimals) that print every value exactly enough.
int decimals_for(const std::vector<double>& values, int max_decimals) {
  for (int d = 0; d < max_decimals; ++d) {
    const double f = pow10i(d);
    const bool exact = std::all_of(values.begin(), values.end(), [f](double v) {
      const double r = v * f;
      return std::abs(r - std::round(r)) <= 1e-6 * std::max(1.0, std::abs(r) * 1e-9);
    });
    if (exact) return d;
  }
  return max_decimals;
}

std::string scientific(double v) {
  if (v == 0) return "0";
  int e = static_cast<int>(std::floor(std::log10(std::abs(v)) + 1e-9));
  double m = v / pow10i(e);
  if (std::abs(m) >= 10.0 - 1e-9) {
    m /= 10.0;
    ++e;
  }
  return fixed(m, decimals_for({m}, 3)) + "e" + std::to_string(e);
}

struct SiUnit {
  double factor;
  const char* suffix;
};

SiUnit si_unit(double max_abs) {
  if (max_abs >= 1e12) return {1e12, "T"};
  if (max_abs >= 1e9) return {1e9, "G"};
  if (max_abs >= 1e6) return {1e6, "M"};
  return {1e3, "k"};
}

std::string single_label(double v) {
  const double a = std::abs(v);
  if (a == 0) return "0";
  if (a >= 1e15 || a < 1e-2) return scientific(v);
  if (a >= 1e4) {
    const SiUnit u = si_unit(a);
    return fixed(v / u.factor, decimals_for({v / u.factor}, 2)) + u.suffix;
  }
  return fixed(v, decimals_for({v}, 4));
}

// ---- text --------------------------------------------------------------------------------------

struct Font {
  int face = cv::FONT_HERSHEY_SIMPLEX;
  double size = 10;   ///< cap height [output px]
  double weight = 1;  ///< stroke width [output px]
};

struct TextSize {
  double w = 0, h = 0;  ///< width and cap height [output px]
};

// The Hershey fonts are ASCII only: spell out the few non-ASCII signs that plot labels use.
std::string hershey(std::string_view s) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kSpelled{{{"\u00b0", "deg"},
                                                                                           {"\u00b5", "u"},
                                                                                           {"\u03bc", "u"},
                                                                                           {"\u00b1", "+/-"},
                                                                                           {"\u00b2", "^2"},
                                                                                           {"\u00b3", "^3"},
                                                                                           {"\u00d7", "x"},
                                                                                           {"\u00b7", "."},
                                                                                           {"\u2013", "-"},
                                                                                           {"\u2014", "-"},
                                                                                           {"\u2212", "-"},
                                                                                           {"\u2026", "..."}}};
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      out += (c >= 0x20 && c != 0x7f) ? static_cast<char>(c) : ' ';
      ++i;
      continue;
    }
    bool spelled = false;
    for (const auto& [utf8, ascii] : kSpelled) {
      if (s.substr(i, utf8.size()) == utf8) {
        out += ascii;
        i += utf8.size();
        spelled = true;
        break;
      }
    }
    if (spelled) continue;
    out += '?';
    ++i;
    while (i < s.size() && (static_cast<unsigned char>(s[i]) & 0xc0) == 0x80) ++i;  // rest of the code point
  }
  return out;
}

double cv_font_scale(const Font& f) {
  return f.size * kSuper / kHersheyCap;
}
int cv_thickness(const Font& f) {
  return std::max(1, static_cast<int>(std::lround(f.weight * kSuper)));
}

TextSize measure(const std::string& s, const Font& f) {
  if (s.empty()) return {0, f.size};
  int base = 0;
  const cv::Size sz = cv::getTextSize(hershey(s), f.face, cv_font_scale(f), cv_thickness(f), &base);
  return {sz.width / static_cast<double>(kSuper), sz.height / static_cast<double>(kSuper)};
}

// `s` shortened with ".." so that it is at most max_w wide ("" if not even that fits).
std::string fit(const std::string& s, double max_w, const Font& f) {
  if (measure(s, f).w <= max_w) return s;
  std::string cut = hershey(s);
  while (!cut.empty()) {
    cut.pop_back();
    while (!cut.empty() && cut.back() == ' ') cut.pop_back();
    if (measure(cut + "..", f).w <= max_w) return cut + "..";
  }
  return {};
}

// ---- drawing surface ---------------------------------------------------------------------------

// Composites `colour` through an 8-bit coverage mask placed at `offset` (supersampled pixels). `dst`
// is a handle: the pixels written are the caller's.
void blend(cv::Mat dst, const cv::Mat& mask, cv::Point offset, Rgba colour, double opacity) {
  const cv::Rect area = cv::Rect(offset, mask.size()) & cv::Rect(0, 0, dst.cols, dst.rows);
  const int op = static_cast<int>(std::lround(std::clamp(opacity, 0.0, 1.0) * 255.0));
  const int c[3] = {colour.r, colour.g, colour.b};
  for (int y = area.y; y < area.y + area.height; ++y) {
    std::uint8_t* d = dst.ptr<std::uint8_t>(y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y - offset.y);
    for (int x = area.x; x < area.x + area.width; ++x) {
      const int w = m[x - offset.x] * op;  // 0..65025
      if (w == 0) continue;
      for (int k = 0; k < 3; ++k) {
        std::uint8_t& p = d[3 * x + k];
        p = static_cast<std::uint8_t>((p * (65025 - w) + c[k] * w + 32512) / 65025);
      }
    }
  }
}

cv::Scalar scalar(Rgba c) {
  return cv::Scalar(c.r, c.g, c.b);
}

// The supersampled RGB image, or a clipped view of it. Every coordinate handed to it is in output
// pixels of the whole figure (x right, y down, pixel (i, j) spans [i, i + 1) x [j, j + 1)).
class Canvas {
 public:
  explicit Canvas(cv::Mat mat, cv::Point2d origin = {0, 0}) : mat_(std::move(mat)), origin_(origin) {}

  /// A view that draws only inside `r` (whole output pixels).
  Canvas region(const cv::Rect& r) const {
    const cv::Rect sub =
        cv::Rect(static_cast<int>(std::lround((r.x - origin_.x) * kSuper)),
                 static_cast<int>(std::lround((r.y - origin_.y) * kSuper)), r.width * kSuper, r.height * kSuper) &
        cv::Rect(0, 0, mat_.cols, mat_.rows);
    return Canvas(mat_(sub), origin_ + cv::Point2d(sub.x / double{kSuper}, sub.y / double{kSuper}));
  }

  /// Axis-aligned box snapped to the supersampled grid: crisp axis lines, ticks and grid.
  void fill_rect(double x0, double y0, double x1, double y1, Rgba c, double opacity = 1.0) const {
    const cv::Rect r = cv::Rect(cv::Point(snap(x0 - origin_.x), snap(y0 - origin_.y)),
                                cv::Point(snap(x1 - origin_.x), snap(y1 - origin_.y))) &
                       cv::Rect(0, 0, mat_.cols, mat_.rows);
    if (r.empty()) return;
    cv::Mat roi = mat_(r);
    if (opacity >= 1.0) {
      roi.setTo(scalar(c));
    } else {
      cv::addWeighted(roi, 1.0 - opacity, cv::Mat(roi.size(), roi.type(), scalar(c)), opacity, 0.0, roi);
    }
  }

  void polyline(const std::vector<cv::Point2d>& pts, Rgba c, double width, double opacity = 1.0) const {
    if (pts.size() < 2) return;
    std::vector<cv::Point> p;
    p.reserve(pts.size());
    for (const auto& q : pts) p.push_back(fixed_point(q));
    const int t = std::max(1, static_cast<int>(std::lround(width * kSuper)));
    paint(c, opacity, [&](cv::Mat& m, const cv::Scalar& s) {
      const cv::Point* data = p.data();
      const int n = static_cast<int>(p.size());
      cv::polylines(m, &data, &n, 1, false, s, t, cv::LINE_AA, kShift);
    });
  }

  void disc(cv::Point2d centre, double radius, Rgba c, double opacity = 1.0) const {
    const cv::Point p = fixed_point(centre);
    const int r = std::max(1, static_cast<int>(std::lround(radius * kFixed)));
    paint(c, opacity,
          [&](cv::Mat& m, const cv::Scalar& s) { cv::circle(m, p, r, s, cv::FILLED, cv::LINE_AA, kShift); });
  }

  void fill_polygons(const std::vector<std::vector<cv::Point2d>>& polys, Rgba c, double opacity = 1.0) const {
    std::vector<std::vector<cv::Point>> p;
    for (const auto& poly : polys) {
      if (poly.size() < 3) continue;
      auto& out = p.emplace_back();
      for (const auto& q : poly) out.push_back(fixed_point(q));
    }
    if (p.empty()) return;
    paint(c, opacity, [&](cv::Mat& m, const cv::Scalar& s) { cv::fillPoly(m, p, s, cv::LINE_AA, kShift); });
  }

  /// Text whose box point (ax, ay) lands at `at`: ax 0 left .. 1 right, ay 0 cap top .. 1 baseline;
  /// then turned by angle_deg counter-clockwise about that point.
  void text(const std::string& s, cv::Point2d at, double ax, double ay, double angle_deg, const Font& f, Rgba c) const {
    const std::string str = hershey(s);
    if (str.empty()) return;
    const double scale = cv_font_scale(f);
    const int thick = cv_thickness(f);
    int base = 0;
    const cv::Size ts = cv::getTextSize(str, f.face, scale, thick, &base);
    const int pad = thick + 2;
    cv::Mat mask(ts.height + base + 2 * pad, ts.width + 2 * pad, CV_8UC1, cv::Scalar(0));
    cv::putText(mask, str, cv::Point(pad, pad + ts.height), f.face, scale, cv::Scalar(255), thick, cv::LINE_AA);
    const cv::Point2d anchor(pad + ax * ts.width, pad + ay * ts.height);
    // canvas position of `at` in OpenCV's pixel-centre convention
    const cv::Point2d target = (at - origin_) * kSuper - cv::Point2d(0.5, 0.5);
    if (angle_deg == 0.0) {
      const cv::Point2d o = target - anchor + cv::Point2d(0.5, 0.5);
      blend(mat_, mask, cv::Point(static_cast<int>(std::floor(o.x)), static_cast<int>(std::floor(o.y))), c, 1.0);
      return;
    }
    cv::Mat rot = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(anchor.x), static_cast<float>(anchor.y)),
                                          angle_deg, 1.0);
    double lo_x = std::numeric_limits<double>::max(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
    for (const cv::Point2d corner :
         {cv::Point2d(0, 0), cv::Point2d(mask.cols, 0), cv::Point2d(0, mask.rows), cv::Point2d(mask.cols, mask.rows)}) {
      const double x = rot.at<double>(0, 0) * corner.x + rot.at<double>(0, 1) * corner.y + rot.at<double>(0, 2);
      const double y = rot.at<double>(1, 0) * corner.x + rot.at<double>(1, 1) * corner.y + rot.at<double>(1, 2);
      lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    }
    lo_x = std::floor(lo_x), lo_y = std::floor(lo_y);
    rot.at<double>(0, 2) -= lo_x;
    rot.at<double>(1, 2) -= lo_y;
    cv::Mat turned;
    cv::warpAffine(mask, turned, rot,
                   cv::Size(static_cast<int>(std::ceil(hi_x - lo_x)) + 1, static_cast<int>(std::ceil(hi_y - lo_y)) + 1),
                   cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    const cv::Point2d o = target - (anchor - cv::Point2d(lo_x, lo_y)) + cv::Point2d(0.5, 0.5);
    blend(mat_, turned, cv::Point(static_cast<int>(std::floor(o.x)), static_cast<int>(std::floor(o.y))), c, 1.0);
  }

  /// How many supersampled pixels inside r are clearly not background (white or grid).
  int ink(const cv::Rect2d& r) const {
    const cv::Rect sub = cv::Rect(cv::Point(snap(r.x - origin_.x), snap(r.y - origin_.y)),
                                  cv::Point(snap(r.x + r.width - origin_.x), snap(r.y + r.height - origin_.y))) &
                         cv::Rect(0, 0, mat_.cols, mat_.rows);
    int n = 0;
    for (int y = sub.y; y < sub.y + sub.height; ++y) {
      const std::uint8_t* p = mat_.ptr<std::uint8_t>(y);
      for (int x = sub.x; x < sub.x + sub.width; ++x) {
        if (std::min({p[3 * x], p[3 * x + 1], p[3 * x + 2]}) < 215) ++n;
      }
    }
    return n;
  }

 private:
  static int snap(double v) { return static_cast<int>(std::lround(v * kSuper)); }

  cv::Point fixed_point(cv::Point2d p) const {
    // pixel-centre convention of OpenCV: supersampled pixel j is centred on j + 0.5 of our coordinates
    return {static_cast<int>(std::lround(((p.x - origin_.x) * kSuper - 0.5) * (1 << kShift))),
            static_cast<int>(std::lround(((p.y - origin_.y) * kSuper - 0.5) * (1 << kShift)))};
  }

  // Opaque shapes go straight in; translucent ones through a coverage mask, so overlaps inside one
  // shape do not darken and anti-aliased edges keep their coverage.
  template <class Draw>
  void paint(Rgba c, double opacity, Draw&& draw) const {
    const double o = opacity * c.a / 255.0;
    if (o <= 0.0) return;
    cv::Mat target = mat_;  // a handle on the same pixels
    if (o >= 1.0) {
      draw(target, scalar(c));
      return;
    }
    cv::Mat mask(mat_.size(), CV_8UC1, cv::Scalar(0));
    draw(mask, cv::Scalar(255));
    blend(target, mask, cv::Point(0, 0), c, o);
  }

  cv::Mat mat_;
  cv::Point2d origin_;
};

// ---- geometry ----------------------------------------------------------------------------------

using Polyline = std::vector<cv::Point2d>;

// Liang-Barsky: clips the segment a-b to r; false when nothing is left. t0/t1 say where the ends went.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, const cv::Rect2d& r, double& t0, double& t1) {
  t0 = 0.0, t1 = 1.0;
  const cv::Point2d d = b - a;
  const auto edge = [&t0, &t1](double p, double q) {
    if (p == 0.0) return q >= 0.0;
    const double t = q / p;
    if (p < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
    return true;
  };
  if (!edge(-d.x, a.x - r.x) || !edge(d.x, r.x + r.width - a.x) || !edge(-d.y, a.y - r.y) ||
      !edge(d.y, r.y + r.height - a.y))
    return false;
  const cv::Point2d start = a;
  a = start + t0 * d;
  b = start + t1 * d;
  return true;
}

// The visible pieces of a polyline: keeps far-away points (huge coordinates) out of OpenCV's ints.
std::vector<Polyline> clip_polyline(const Polyline& pts, const cv::Rect2d& r) {
  std::vector<Polyline> pieces;
  Polyline current;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    cv::Point2d a = pts[i - 1], b = pts[i];
    double t0 = 0, t1 = 1;
    if (!clip_segment(a, b, r, t0, t1)) {
      if (current.size() >= 2) pieces.push_back(std::move(current));
      current.clear();
      continue;
    }
    if (current.empty() || t0 > 0.0) {
      if (current.size() >= 2) pieces.push_back(std::move(current));
      current = {a};
    }
    current.push_back(b);
    if (t1 < 1.0) {
      pieces.push_back(std::move(current));
      current.clear();
    }
  }
  if (current.size() >= 2) pieces.push_back(std::move(current));
  return pieces;
}

// Sutherland-Hodgman against the four sides of r.
Polyline clip_polygon(Polyline poly, const cv::Rect2d& r) {
  const auto cut = [&poly](auto inside, auto cross) {
    Polyline out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const cv::Point2d& a = poly[i];
      const cv::Point2d& b = poly[(i + 1) % poly.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) out.push_back(cross(a, b));
    }
    poly = std::move(out);
  };
  const auto at_x = [](double x) {
    return [x](cv::Point2d a, cv::Point2d b) { return cv::Point2d(x, a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x)); };
  };
  const auto at_y = [](double y) {
    return [y](cv::Point2d a, cv::Point2d b) { return cv::Point2d(a.x + (b.x - a.x) * (y - a.y) / (b.y - a.y), y); };
  };
  const double x0 = r.x, x1 = r.x + r.width, y0 = r.y, y1 = r.y + r.height;
  cut([x0](cv::Point2d p) { return p.x >= x0; }, at_x(x0));
  cut([x1](cv::Point2d p) { return p.x <= x1; }, at_x(x1));
  cut([y0](cv::Point2d p) { return p.y >= y0; }, at_y(y0));
  cut([y1](cv::Point2d p) { return p.y <= y1; }, at_y(y1));
  return poly;
}

// Splits a polyline into dashes `on` long with `off` between, the pattern running across vertices.
std::vector<Polyline> dash(const Polyline& pts, double on, double off) {
  std::vector<Polyline> out;
  if (pts.size() < 2) return out;
  bool drawing = true;
  double left = on;
  Polyline current{pts.front()};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1], b = pts[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len <= 0.0) continue;
    double pos = 0.0;
    while (len - pos > left) {
      pos += left;
      const cv::Point2d p = a + (b - a) * (pos / len);
      if (drawing) {
        current.push_back(p);
        out.push_back(std::move(current));
        current.clear();
      } else {
        current = {p};
      }
      drawing = !drawing;
      left = drawing ? on : off;
    }
    left -= len - pos;
    if (drawing) current.push_back(b);
  }
  if (drawing && current.size() >= 2) out.push_back(std::move(current));
  return out;
}

// ---- scales and ticks --------------------------------------------------------------------------

struct Scale {
  double lo = 0, hi = 1;
  bool log = false;
  bool valid(double v) const { return std::isfinite(v) && (!log || v > 0); }
  double t(double v) const { return log ? std::log10(v) : v; }
};

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  bool empty() const { return lo > hi; }
};

// Non-degenerate limits: constant data gets a span around it, data down to a bar's base sticks to
// zero (no margin below the bars), explicit limits are taken as they are.
Scale make_scale(Range r, bool log, bool sticky_zero, const std::optional<std::pair<double, double>>& lim) {
  Scale s;
  s.log = log;
  const bool fixed_lim =
      lim && std::isfinite(lim->first) && std::isfinite(lim->second) && (!log || std::min(lim->first, lim->second) > 0);
  if (fixed_lim) {
    r = Range{};
    r.add(lim->first);
    r.add(lim->second);
  } else if (r.empty()) {
    s.lo = log ? 1.0 : 0.0;
    s.hi = log ? 10.0 : 1.0;
    return s;
  }
  double lo = log ? std::log10(r.lo) : r.lo;
  double hi = log ? std::log10(r.hi) : r.hi;
  if (lo == hi) {
    if (!log && sticky_zero && !fixed_lim && lo == 0.0) {
      hi = 1.0;
    } else {
      const double d = log ? 0.5 : (lo == 0.0 ? 1.0 : std::abs(lo) * 0.1);
      lo -= d;
      hi += d;
    }
  } else if (!fixed_lim && std::isfinite(hi - lo)) {
    const double span = hi - lo;
    if (!(sticky_zero && !log && lo == 0.0)) lo -= kMargin * span;
    if (!(sticky_zero && !log && hi == 0.0)) hi += kMargin * span;
  }
  if (log) lo = std::pow(10.0, lo), hi = std::pow(10.0, hi);
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) || (log && lo <= 0)) {
    lo = log ? 1.0 : 0.0;
    hi = log ? 10.0 : 1.0;
  }
  s.lo = lo;
  s.hi = hi;
  return s;
}

struct Ticks {
  std::vector<double> at;  ///< data values (categories: their index)
  std::vector<std::string> labels;
  std::vector<double> minor;
  double angle = 0;      ///< label rotation [deg]
  double extent = 0;     ///< room the labels need across the axis [px]: x their height, y their width
  double last_half = 0;  ///< x: half the width of the last label (how far it may reach past the axes)
};

// ---- style -------------------------------------------------------------------------------------

struct Style {
  double s = 1.0;  ///< Figure::scale
  Font tick, label, title, suptitle, legend;
  double pad;                   ///< around a cell's contents
  double tick_len, tick_gap;    ///< tick marks, and from them to their labels
  double label_gap, title_gap;  ///< from tick labels to the axis label, from the title to the frame
  double line;                  ///< axis, tick and grid lines: whole pixels, so they stay crisp
  double line_step;             ///< between the lines of a wrapped category name
  double row, swatch, swatch_gap, box_pad, box_vpad, inset;  ///< legend: row height, swatch, padding, inset

  explicit Style(double scale)
      : s(scale),
        tick{cv::FONT_HERSHEY_SIMPLEX, 10.0 * scale, 1.0 * scale},
        label{cv::FONT_HERSHEY_SIMPLEX, 11.0 * scale, 1.0 * scale},
        title{cv::FONT_HERSHEY_DUPLEX, 12.5 * scale, 1.0 * scale},
        suptitle{cv::FONT_HERSHEY_DUPLEX, 15.5 * scale, 1.0 * scale},
        legend{cv::FONT_HERSHEY_SIMPLEX, 10.0 * scale, 1.0 * scale},
        pad(10 * scale),
        tick_len(4 * scale),
        tick_gap(4 * scale),
        label_gap(8 * scale),
        title_gap(10 * scale),
        line(std::max(1.0, std::round(scale))),
        line_step(1.6 * tick.size),
        row(legend.size + 9 * scale),
        swatch(26 * scale),
        swatch_gap(7 * scale),
        box_pad(8 * scale),
        box_vpad(4 * scale),
        inset(8 * scale) {}

  double descent(const Font& f) const { return 0.35 * f.size; }
};

std::size_t category_count(const AxesSpec& a) {
  std::size_t n = a.categories.size();
  if (n == 0) {
    for (const auto& s : a.series)
      if (s.kind == SeriesKind::kBars) n = std::max(n, s.y.size());
  }
  return n;
}

// Bottom and top of each bar, in series order: grouped from zero, or stacked (positive values upwards,
// negative ones downwards from zero). NaN for no bar.
struct BarBox {
  double x0, x1, y0, y1;
};

std::vector<std::vector<BarBox>> bar_boxes(const AxesSpec& a) {
  std::vector<const Series*> bars;
  for (const auto& s : a.series)
    if (s.kind == SeriesKind::kBars) bars.push_back(&s);
  const std::size_t n = category_count(a);
  const double k = static_cast<double>(bars.size());
  std::vector<std::vector<BarBox>> out(bars.size());
  std::vector<double> up(n, 0.0), down(n, 0.0);
  constexpr double kGroup = 0.8;  // share of a category's slot that its bars fill
  for (std::size_t j = 0; j < bars.size(); ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      const double v = i < bars[j]->y.size() ? bars[j]->y[i] : std::numeric_limits<double>::quiet_NaN();
      const double c = static_cast<double>(i);
      if (!std::isfinite(v)) {
        out[j].push_back({c, c, std::nan(""), std::nan("")});
      } else if (a.stacked) {
        double& base = v >= 0 ? up[i] : down[i];
        out[j].push_back({c - kGroup / 2, c + kGroup / 2, base, base + v});
        base += v;
      } else {
        const double w = kGroup / k;
        const double x0 = c - kGroup / 2 + static_cast<double>(j) * w;
        out[j].push_back({x0, x0 + w, 0.0, v});
      }
    }
  }
  return out;
}

struct Bounds {
  Range x, y;
  bool sticky_zero = false;  ///< bars or histograms: zero is their base
  bool has_data = false;
};

Bounds data_bounds(const AxesSpec& a) {
  Bounds b;
  const Scale ys{0, 1, a.log_y};
  for (const auto& s : a.series) {
    switch (s.kind) {
      case SeriesKind::kLine:
      case SeriesKind::kScatter:
      case SeriesKind::kStep:
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
          if (std::isfinite(s.x[i]) && ys.valid(s.y[i])) b.x.add(s.x[i]), b.y.add(s.y[i]);
        }
        break;
      case SeriesKind::kBand:
        for (std::size_t i = 0; i < std::min({s.x.size(), s.y.size(), s.y2.size()}); ++i) {
          if (!std::isfinite(s.x[i])) continue;
          bool any = false;
          for (const double v : {s.y[i], s.y2[i]}) {
            if (ys.valid(v)) b.y.add(v), any = true;
          }
          if (any) b.x.add(s.x[i]);
        }
        break;
      case SeriesKind::kHLine:
        if (!s.y.empty() && ys.valid(s.y[0])) b.y.add(s.y[0]);
        break;
      case SeriesKind::kVLine:
        if (!s.x.empty() && std::isfinite(s.x[0])) b.x.add(s.x[0]);
        break;
      case SeriesKind::kHistogram:
        if (s.x.size() >= 2) {
          b.x.add(s.x.front());
          b.x.add(s.x.back());
          b.sticky_zero = true;
          if (!a.log_y) b.y.add(0.0);
          for (const double c : s.y)
            if (ys.valid(c)) b.y.add(c);
        }
        break;
      case SeriesKind::kBars:
      case SeriesKind::kText:
        break;
    }
  }
  b.has_data = !b.x.empty() || !b.y.empty();
  const std::size_t n = category_count(a);
  if (n > 0) {
    b.x.add(-0.5);
    b.x.add(static_cast<double>(n) - 0.5);
    b.sticky_zero = true;
    bool any_bar = false;
    for (const auto& boxes : bar_boxes(a)) {
      for (const auto& box : boxes) {
        if (!std::isfinite(box.y1)) continue;
        any_bar = true;
        for (const double v : {box.y0, box.y1})
          if (ys.valid(v)) b.y.add(v);
      }
    }
    if (any_bar && !a.log_y) b.y.add(0.0);
    b.has_data = b.has_data || any_bar;
  }
  return b;
}

// Each label that is wider than `room` split at the space that best balances its two lines; nullopt
// when some label does not fit in two lines.
std::optional<std::vector<std::string>> wrap_two_lines(const std::vector<std::string>& labels, double room,
                                                       const Font& f) {
  std::vector<std::string> out;
  for (const auto& l : labels) {
    if (measure(l, f).w <= room) {
      out.push_back(l);
      continue;
    }
    double best = std::numeric_limits<double>::max();
    std::string split;
    for (std::size_t at = l.find(' '); at != std::string::npos; at = l.find(' ', at + 1)) {
      const double w = std::max(measure(l.substr(0, at), f).w, measure(l.substr(at + 1), f).w);
      if (w < best) best = w, split = l.substr(0, at) + "\n" + l.substr(at + 1);
    }
    if (best > room) return std::nullopt;
    out.push_back(split);
  }
  return out;
}

Ticks x_ticks(const AxesSpec& a, const Scale& xs, double plot_w, const Style& st) {
  Ticks t;
  const std::size_t n = category_count(a);
  if (n > 0) {
    const double slot = plot_w / (xs.hi - xs.lo);  // px per category
    const double room = slot - 6 * st.s;
    std::vector<std::string> labels(a.categories.begin(), a.categories.end());
    labels.resize(n);
    double widest = 0;
    for (const auto& l : labels) widest = std::max(widest, measure(l, st.tick).w);
    std::size_t every = 1;
    if (widest <= room) {
      t.extent = st.tick.size + st.descent(st.tick);
    } else if (auto wrapped = wrap_two_lines(labels, room, st.tick)) {
      labels = std::move(*wrapped);
      t.extent = st.line_step + st.tick.size + st.descent(st.tick);
    } else {
      // crowded: turned by 45 degrees, shortened, and only every n-th if even that overlaps
      t.angle = 45;
      every = static_cast<std::size_t>(std::max(1.0, std::ceil(st.tick.size * 1.6 / (slot * kSin45))));
      const double max_w = 120 * st.s;
      for (auto& l : labels) l = fit(l, max_w, st.tick);
      double longest = 0;
      for (const auto& l : labels) longest = std::max(longest, measure(l, st.tick).w);
      t.extent = (longest + st.tick.size) * kSin45;
    }
    for (std::size_t i = 0; i < n; i += every) {
      const double c = static_cast<double>(i);
      if (c < xs.lo || c > xs.hi) continue;
      t.at.push_back(c);
      t.labels.push_back(labels[i]);
    }
    if (t.angle == 0 && !t.labels.empty()) t.last_half = measure(t.labels.back(), st.tick).w / 2;
    return t;
  }
  const double gap = 14 * st.s;
  for (int target = std::clamp(static_cast<int>(plot_w / (90 * st.s)), 2, 10); target >= 1; --target) {
    t.at = nice_ticks(xs.lo, xs.hi, target);
    t.labels = tick_labels(t.at);
    double total = 0;
    for (const auto& l : t.labels) total += measure(l, st.tick).w + gap;
    if (total <= plot_w) break;
  }
  t.extent = st.tick.size + st.descent(st.tick);
  if (!t.labels.empty()) t.last_half = measure(t.labels.back(), st.tick).w / 2;
  return t;
}

Ticks y_ticks(const Scale& ys, double plot_h, const Style& st) {
  Ticks t;
  // fewer ticks until their labels have room above each other (only ever needed in small cells)
  for (int target = std::clamp(static_cast<int>(plot_h / (48 * st.s)), 2, 8); target >= 1; --target) {
    t.at = ys.log ? log_ticks(ys.lo, ys.hi, target) : nice_ticks(ys.lo, ys.hi, target);
    if (t.at.size() < 2 || plot_h / static_cast<double>(t.at.size() - 1) >= 1.6 * st.tick.size) break;
  }
  if (t.at.size() >= 2 && plot_h / static_cast<double>(t.at.size() - 1) < 1.6 * st.tick.size) t.at.resize(1);
  t.labels = tick_labels(t.at, ys.log);
  if (ys.log) {
    const int e0 = static_cast<int>(std::floor(std::log10(ys.lo)));
    const int e1 = static_cast<int>(std::ceil(std::log10(ys.hi)));
    if (e1 - e0 <= 8) {
      for (int e = e0; e <= e1; ++e) {
        for (int m = 1; m <= 9; ++m) {
          const double v = scaled(m, e);
          if (v < ys.lo || v > ys.hi) continue;
          const bool major =
              std::any_of(t.at.begin(), t.at.end(), [v](double u) { return std::abs(u - v) <= 1e-9 * v; });
          if (!major) t.minor.push_back(v);
        }
      }
    }
  }
  for (const auto& l : t.labels) t.extent = std::max(t.extent, measure(l, st.tick).w);
  return t;
}

// ---- drawing -----------------------------------------------------------------------------------

// Data to figure pixels. The extreme values land on the centre of the frame lines.
struct View {
  Scale xs, ys;
  cv::Rect2d plot;
  double inset = 0.5;

  double px(double v) const {
    return plot.x + inset + (xs.t(v) - xs.t(xs.lo)) / (xs.t(xs.hi) - xs.t(xs.lo)) * (plot.width - 2 * inset);
  }
  double py(double v) const {
    return plot.y + plot.height - inset -
           (ys.t(v) - ys.t(ys.lo)) / (ys.t(ys.hi) - ys.t(ys.lo)) * (plot.height - 2 * inset);
  }
  std::optional<cv::Point2d> map(double x, double y) const {
    if (!xs.valid(x) || !ys.valid(y)) return std::nullopt;
    const cv::Point2d p(px(x), py(y));
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
    return p;
  }
  cv::Rect2d grown(double by) const { return {plot.x - by, plot.y - by, plot.width + 2 * by, plot.height + 2 * by}; }
};

// Collects a polyline point by point. Dense data has many points per pixel column: of each stretch
// of consecutive points in one column of the supersampled image only the first, lowest, highest and
// last are kept, which draws the same picture at a cost bounded by the plot's width rather than by
// the number of samples.
class Thinner {
 public:
  void add(cv::Point2d p) {
    const double column = std::floor(p.x * kSuper);
    if (count_ > 0 && column == column_) {
      ++count_;
      if (p.y < low_.y) low_ = p, low_at_ = count_;
      if (p.y > high_.y) high_ = p, high_at_ = count_;
      last_ = p;
      return;
    }
    flush();
    column_ = column;
    first_ = low_ = high_ = last_ = p;
    count_ = low_at_ = high_at_ = 1;
  }
  bool empty() const { return count_ == 0 && out_.empty(); }
  Polyline take() {
    flush();
    return std::exchange(out_, {});
  }

 private:
  void flush() {
    if (count_ == 0) return;
    out_.push_back(first_);
    // the extremes in the order they came, unless they are the first or last point anyway
    const bool low_first = low_at_ < high_at_;
    for (const auto& [p, at] : {low_first ? std::pair{low_, low_at_} : std::pair{high_, high_at_},
                                low_first ? std::pair{high_, high_at_} : std::pair{low_, low_at_}}) {
      if (at != 1 && at != count_) out_.push_back(p);
    }
    if (count_ > 1) out_.push_back(last_);
    count_ = 0;
  }

  Polyline out_;
  double column_ = 0;
  cv::Point2d first_, low_, high_, last_;
  long count_ = 0, low_at_ = 0, high_at_ = 0;
};

void stroke(const Canvas& c, const Polyline& pts, const View& v, Rgba colour, double width, bool dashed,
            double opacity = 1.0) {
  for (const auto& piece : clip_polyline(pts, v.grown(width + 2))) {
    if (!dashed) {
      c.polyline(piece, colour, width, opacity);
      continue;
    }
    // OpenCV rounds the ends of thick lines by half the width: the pattern allows for it
    const double on = std::max(1.0, 3.0 * width), off = 3.5 * width;
    for (const auto& d : dash(piece, on, off)) c.polyline(d, colour, width, opacity);
  }
}

// The runs of consecutive valid samples, mapped to pixels and thinned out.
std::vector<Polyline> runs(const View& v, const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<Polyline> out;
  Thinner run;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (const auto p = v.map(x[i], y[i])) {
      run.add(*p);
    } else if (!run.empty()) {
      out.push_back(run.take());
    }
  }
  if (!run.empty()) out.push_back(run.take());
  return out;
}

std::vector<Polyline> step_runs(const View& v, const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<Polyline> out;
  Thinner run;
  const std::size_t n = std::min(x.size(), y.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = v.map(x[i], y[i]);
    if (!p) {
      if (!run.empty()) out.push_back(run.take());
      continue;
    }
    run.add(*p);
    // y[i] holds until the next sample's time, even when that sample's value is missing
    if (i + 1 < n) {
      if (const auto q = v.map(x[i + 1], y[i])) run.add(*q);
    }
  }
  if (!run.empty()) out.push_back(run.take());
  return out;
}

double bar_base(const View& v) {
  return v.ys.log ? v.ys.lo : 0.0;
}

void draw_series(const Canvas& c, const AxesSpec& a, const View& v, const Style& st) {
  const Canvas inside = c.region(cv::Rect(static_cast<int>(v.plot.x), static_cast<int>(v.plot.y),
                                          static_cast<int>(v.plot.width), static_cast<int>(v.plot.height)));
  const auto boxes = bar_boxes(a);
  std::size_t bar_index = 0;
  for (const auto& s : a.series) {
    const double w = s.width * st.s;
    switch (s.kind) {
      case SeriesKind::kLine:
        for (const auto& run : runs(v, s.x, s.y)) stroke(inside, run, v, s.colour, w, s.dashed);
        break;
      case SeriesKind::kStep:
        for (const auto& run : step_runs(v, s.x, s.y)) stroke(inside, run, v, s.colour, w, s.dashed);
        break;
      case SeriesKind::kScatter: {
        const double r = s.radius * st.s;
        const cv::Rect2d keep = v.grown(r + 1);
        for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
          const auto p = v.map(s.x[i], s.y[i]);
          if (p && keep.contains(*p)) inside.disc(*p, r, s.colour);
        }
        break;
      }
      case SeriesKind::kBand: {
        std::vector<Polyline> polys;
        Thinner upper, lower;
        const auto flush = [&]() {
          if (upper.empty()) return;
          Polyline poly = upper.take();
          const Polyline bottom = lower.take();
          if (poly.size() < 2) return;
          poly.insert(poly.end(), bottom.rbegin(), bottom.rend());
          polys.push_back(clip_polygon(std::move(poly), v.grown(1)));
        };
        for (std::size_t i = 0; i < std::min({s.x.size(), s.y.size(), s.y2.size()}); ++i) {
          // on a log axis a lower bound <= 0 reaches down to the bottom
          const double lo = (v.ys.log && std::isfinite(s.y[i]) && s.y[i] <= 0) ? v.ys.lo : s.y[i];
          const auto p = v.map(s.x[i], s.y2[i]);
          const auto q = v.map(s.x[i], lo);
          if (p && q) {
            upper.add(*p);
            lower.add(*q);
          } else {
            flush();
          }
        }
        flush();
        inside.fill_polygons(polys, s.colour, s.alpha);
        break;
      }
      case SeriesKind::kHLine:
        if (!s.y.empty() && v.ys.valid(s.y[0])) {
          const double y = v.py(s.y[0]);
          if (std::isfinite(y)) stroke(inside, {{v.plot.x, y}, {v.plot.x + v.plot.width, y}}, v, s.colour, w, s.dashed);
        }
        break;
      case SeriesKind::kVLine:
        if (!s.x.empty() && v.xs.valid(s.x[0])) {
          const double x = v.px(s.x[0]);
          if (std::isfinite(x))
            stroke(inside, {{x, v.plot.y}, {x, v.plot.y + v.plot.height}}, v, s.colour, w, s.dashed);
        }
        break;
      case SeriesKind::kBars: {
        std::vector<Polyline> polys;
        for (const auto& box : boxes[bar_index++]) {
          if (!std::isfinite(box.y1)) continue;
          double y0 = box.y0, y1 = box.y1;
          if (v.ys.log) {
            if (y1 <= 0) continue;
            if (y0 <= 0) y0 = bar_base(v);
          }
          double px0 = v.px(box.x0), px1 = v.px(box.x1);
          double py0 = v.py(y0), py1 = v.py(y1);
          if (!std::isfinite(px0) || !std::isfinite(px1) || !std::isfinite(py0) || !std::isfinite(py1)) continue;
          // a hairline of background between neighbours and between stacked pieces
          const double gap = std::min(0.5 * st.s, 0.15 * std::abs(px1 - px0));
          px0 += gap, px1 -= gap;
          if (y0 != 0.0) py0 += (py1 < py0 ? -gap : gap);
          polys.push_back(clip_polygon({{px0, py0}, {px1, py0}, {px1, py1}, {px0, py1}}, v.grown(1)));
        }
        inside.fill_polygons(polys, s.colour);
        break;
      }
      case SeriesKind::kHistogram: {
        if (s.x.size() < 2) break;
        const double base = bar_base(v);
        Polyline outline;
        for (std::size_t i = 0; i + 1 < s.x.size() && i < s.y.size(); ++i) {
          const double h = v.ys.valid(s.y[i]) ? s.y[i] : base;
          if (i == 0) outline.push_back({v.px(s.x[0]), v.py(base)});
          outline.push_back({v.px(s.x[i]), v.py(h)});
          outline.push_back({v.px(s.x[i + 1]), v.py(h)});
        }
        outline.push_back({v.px(s.x.back()), v.py(base)});
        const bool finite = std::all_of(outline.begin(), outline.end(),
                                        [](const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); });
        if (!finite) break;
        inside.fill_polygons({clip_polygon(outline, v.grown(1))}, s.colour, s.alpha);
        stroke(inside, outline, v, s.colour, w, false);
        break;
      }
      case SeriesKind::kText:
        break;
    }
  }
}

void draw_notes(const Canvas& c, const AxesSpec& a, const View& v, const Style& st) {
  for (const auto& s : a.series) {
    if (s.kind != SeriesKind::kText || s.x.empty() || s.y.empty()) continue;
    const auto p = v.map(s.x[0], s.y[0]);
    if (!p || !v.plot.contains(*p)) continue;
    c.text(s.text, *p, 0.0, 0.5, 0.0, st.tick, kTextColour);
  }
}

void draw_swatch(const Canvas& c, const Series& s, cv::Rect2d box, const Style& st) {
  const double cy = box.y + box.height / 2;
  switch (s.kind) {
    case SeriesKind::kLine:
    case SeriesKind::kStep:
    case SeriesKind::kHLine:
    case SeriesKind::kVLine: {
      const double w = std::min(s.width, 4.0) * st.s;
      const Polyline pts{{box.x + w / 2, cy}, {box.x + box.width - w / 2, cy}};
      if (!s.dashed) {
        c.polyline(pts, s.colour, w);
      } else {
        for (const auto& d : dash(pts, std::max(1.0, 2.5 * w), 3.0 * w)) c.polyline(d, s.colour, w);
      }
      break;
    }
    case SeriesKind::kScatter:
      c.disc({box.x + box.width / 2, cy}, std::min(s.radius * st.s, box.height * 0.4), s.colour);
      break;
    case SeriesKind::kBand:
      c.fill_polygons({{box.tl(), {box.x + box.width, box.y}, box.br(), {box.x, box.y + box.height}}}, s.colour,
                      std::max(s.alpha, 0.35));
      break;
    case SeriesKind::kBars:
      c.fill_polygons({{box.tl(), {box.x + box.width, box.y}, box.br(), {box.x, box.y + box.height}}}, s.colour);
      break;
    case SeriesKind::kHistogram: {
      const Polyline edge{box.tl(), {box.x + box.width, box.y}, box.br(), {box.x, box.y + box.height}};
      c.fill_polygons({edge}, s.colour, s.alpha);
      Polyline closed = edge;
      closed.push_back(edge.front());
      c.polyline(closed, s.colour, std::min(s.width, 2.0) * st.s);
      break;
    }
    case SeriesKind::kText:
      break;
  }
}

// ---- legend and layout -------------------------------------------------------------------------

struct Legend {
  std::vector<const Series*> entries;  ///< each drawn with a swatch
  std::vector<std::string> texts;      ///< their labels, shortened to fit
  std::string more;                    ///< "+N more" when not every entry fits
  double w = 0, h = 0;
  bool empty() const { return texts.empty() && more.empty(); }
};

bool wants_legend(const AxesSpec& a) {
  if (!a.legend.value_or(true)) return false;
  return std::any_of(a.series.begin(), a.series.end(),
                     [](const Series& s) { return !s.label.empty() && s.kind != SeriesKind::kText; });
}

// The legend's rows in a box at most max_w x max_h (empty when not even one row fits).
Legend make_legend(const AxesSpec& a, double max_w, double max_h, const Style& st) {
  Legend lg;
  if (!wants_legend(a)) return lg;
  std::vector<const Series*> all;
  for (const auto& s : a.series)
    if (!s.label.empty() && s.kind != SeriesKind::kText) all.push_back(&s);
  const double max_text = max_w - 2 * st.box_pad - st.swatch - st.swatch_gap;
  const int max_rows = static_cast<int>((max_h - 2 * st.box_vpad) / st.row);
  if (max_text < 20 * st.s || max_rows < 1) return lg;
  std::size_t shown = all.size();
  if (static_cast<int>(all.size()) > max_rows) {
    shown = static_cast<std::size_t>(max_rows - 1);
    lg.more = "+" + std::to_string(all.size() - shown) + " more";
  }
  double text_w = lg.more.empty() ? 0.0 : measure(lg.more, st.legend).w;
  for (std::size_t i = 0; i < shown; ++i) {
    lg.entries.push_back(all[i]);
    lg.texts.push_back(fit(all[i]->label, max_text, st.legend));
    text_w = std::max(text_w, measure(lg.texts.back(), st.legend).w);
  }
  const double rows = static_cast<double>(shown + (lg.more.empty() ? 0 : 1));
  lg.w = std::round(2 * st.box_pad + st.swatch + st.swatch_gap + text_w);
  lg.h = std::round(2 * st.box_vpad + rows * st.row);
  return lg;
}

struct Margins {
  double l = 0, r = 0, t = 0, b = 0;
};

struct AxesLayout {
  bool shown = false;
  bool has_data = false;
  cv::Rect cell;
  cv::Rect plot;  ///< data area, whole pixels
  Scale xs, ys;
  Ticks xt, yt;
  Legend legend;
  cv::Point2d legend_at;        ///< top-left corner of the legend box
  bool legend_outside = false;  ///< every corner of the data area was busy: the legend is to its right
};

View view_of(const AxesLayout& l, const Style& st) {
  return View{l.xs, l.ys, cv::Rect2d(l.plot), st.line / 2};
}

Margins margins_for(const AxesSpec& a, const Ticks& xt, const Ticks& yt, const Style& st) {
  Margins m;
  const double ticks = st.tick_len + st.tick_gap;
  m.l = st.pad + yt.extent + ticks + (a.ylabel.empty() ? 0 : st.label.size + st.descent(st.label) + st.label_gap);
  m.b = ticks + xt.extent + (a.xlabel.empty() ? 0 : st.label_gap + st.label.size + st.descent(st.label)) + st.pad;
  m.t = st.pad + (a.title.empty() ? st.tick.size / 2 : st.title.size + st.descent(st.title) + st.title_gap);
  m.r = std::max(1.6 * st.pad, xt.last_half + 3 * st.s);
  return m;
}

// The legend goes in the upper right, or in the corner that covers the least of what the series draw
// (measured on a scratch rendering of them); true when every corner is clearly busy.
bool place_legend_inside(const AxesSpec& a, AxesLayout& l, const Style& st) {
  l.legend = make_legend(a, l.plot.width - 2 * st.inset, l.plot.height - 2 * st.inset, st);
  l.legend_outside = false;
  if (l.legend.empty()) return wants_legend(a);
  cv::Mat scratch(l.plot.height * kSuper, l.plot.width * kSuper, CV_8UC3, scalar(kWhite));
  const Canvas canvas(scratch, cv::Point2d(l.plot.x, l.plot.y));
  const View v = view_of(l, st);
  draw_series(canvas, a, v, st);
  draw_notes(canvas, a, v, st);
  const double left = l.plot.x + st.inset, right = l.plot.x + l.plot.width - st.inset - l.legend.w;
  const double top = l.plot.y + st.inset, bottom = l.plot.y + l.plot.height - st.inset - l.legend.h;
  const std::array<cv::Point2d, 4> corners{{{right, top}, {left, top}, {right, bottom}, {left, bottom}}};
  int least = std::numeric_limits<int>::max();
  for (const auto& corner : corners) {
    const int ink = canvas.ink(cv::Rect2d(corner, cv::Size2d(l.legend.w, l.legend.h)));
    if (ink < least) least = ink, l.legend_at = corner;
  }
  constexpr double kBusy = 0.03;  // share of the box's pixels that may be hidden
  return least > kBusy * l.legend.w * l.legend.h * kSuper * kSuper;
}

bool place_legend_outside(const AxesSpec& a, AxesLayout& l, const Style& st) {
  const Legend lg = make_legend(a, std::min(220 * st.s, 0.4 * l.cell.width), l.cell.height - 2 * st.pad, st);
  if (lg.empty()) return false;
  l.legend = lg;
  l.legend_outside = true;
  l.legend_at = cv::Point2d(l.plot.x + l.plot.width + st.inset, l.plot.y);
  return true;
}

struct FigureLayout {
  Style style;
  std::vector<AxesLayout> axes;
};

FigureLayout lay_out(int width, int height, int rows, int cols, double scale, const std::string& title,
                     const std::vector<Axes>& axes) {
  FigureLayout f{Style(scale), {}};
  const Style& st = f.style;
  const double band = title.empty() ? 0.0 : st.pad + st.suptitle.size + st.descent(st.suptitle) + 0.5 * st.pad;
  const std::size_t n = axes.size();
  const auto ncols = static_cast<std::size_t>(cols);
  f.axes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    AxesLayout& l = f.axes[i];
    const AxesSpec& a = axes[i].spec();
    const int r = static_cast<int>(i / ncols), c = static_cast<int>(i % ncols);
    const int x0 = width * c / cols, x1 = width * (c + 1) / cols;
    const int y0 = static_cast<int>(std::lround(band + (height - band) * r / rows));
    const int y1 = static_cast<int>(std::lround(band + (height - band) * (r + 1) / rows));
    l.cell = cv::Rect(x0, y0, x1 - x0, std::max(1, y1 - y0));
    l.shown = a.touched;
    const Bounds b = data_bounds(a);
    l.has_data = b.has_data;
    l.xs = make_scale(b.x, false, false, a.xlim);
    if (category_count(a) > 0 && !a.xlim) l.xs = Scale{b.x.lo, b.x.hi, false};  // bars fill the axes
    l.ys = make_scale(b.y, a.log_y, b.sticky_zero, a.ylim);
  }
  // Margins depend on the tick labels, which depend on the plot size: iterate. The plots of a column
  // share their left and right edges, those of a row their top and bottom.
  std::vector<Margins> need(n, Margins{70 * scale, 16 * scale, 34 * scale, 48 * scale});
  std::vector<double> legend_room(n, 0.0);
  const auto align = [&]() {
    std::vector<Margins> col(ncols), row(static_cast<std::size_t>(rows));
    for (std::size_t i = 0; i < n; ++i) {
      if (!f.axes[i].shown) continue;
      Margins& mc = col[i % ncols];
      Margins& mr = row[i / ncols];
      mc.l = std::max(mc.l, need[i].l), mc.r = std::max(mc.r, need[i].r);
      mr.t = std::max(mr.t, need[i].t), mr.b = std::max(mr.b, need[i].b);
    }
    for (std::size_t i = 0; i < n; ++i) {
      AxesLayout& l = f.axes[i];
      const Margins& mc = col[i % ncols];
      const Margins& mr = row[i / ncols];
      int x0 = l.cell.x + static_cast<int>(std::lround(mc.l));
      // a legend beside the plot takes room from its own axes only
      int x1 = l.cell.x + l.cell.width - static_cast<int>(std::lround(std::max(mc.r, need[i].r + legend_room[i])));
      int y0 = l.cell.y + static_cast<int>(std::lround(mr.t));
      int y1 = l.cell.y + l.cell.height - static_cast<int>(std::lround(mr.b));
      // a cell too small for its labels still gets a data area (its labels may then overlap)
      if (x1 - x0 < 8) x0 = l.cell.x + l.cell.width / 4, x1 = std::max(x0 + 1, l.cell.x + 3 * l.cell.width / 4);
      if (y1 - y0 < 8) y0 = l.cell.y + l.cell.height / 4, y1 = std::max(y0 + 1, l.cell.y + 3 * l.cell.height / 4);
      l.plot = cv::Rect(x0, y0, x1 - x0, y1 - y0);
    }
  };
  const auto ticks_for = [&](std::size_t i) {
    AxesLayout& l = f.axes[i];
    l.xt = x_ticks(axes[i].spec(), l.xs, l.plot.width, st);
    l.yt = y_ticks(l.ys, l.plot.height, st);
  };
  const auto fit_margins = [&]() {
    for (int pass = 0; pass < 3; ++pass) {
      align();
      for (std::size_t i = 0; i < n; ++i) {
        if (!f.axes[i].shown) continue;
        ticks_for(i);
        need[i] = margins_for(axes[i].spec(), f.axes[i].xt, f.axes[i].yt, st);
      }
    }
    align();
    for (std::size_t i = 0; i < n; ++i)
      if (f.axes[i].shown) ticks_for(i);
  };
  fit_margins();
  bool moved = false;
  for (std::size_t i = 0; i < n; ++i) {
    AxesLayout& l = f.axes[i];
    if (!l.shown || !place_legend_inside(axes[i].spec(), l, st)) continue;
    const Legend outside =
        make_legend(axes[i].spec(), std::min(220 * st.s, 0.4 * l.cell.width), l.cell.height - 2 * st.pad, st);
    if (outside.empty()) continue;  // no room beside the plot either: keep the best corner
    legend_room[i] = outside.w + st.inset;
    moved = true;
  }
  if (moved) {
    fit_margins();
    for (std::size_t i = 0; i < n; ++i) {
      AxesLayout& l = f.axes[i];
      if (!l.shown) continue;
      const bool outside = legend_room[i] > 0 && place_legend_outside(axes[i].spec(), l, st);
      if (!outside) place_legend_inside(axes[i].spec(), l, st);
    }
  }
  return f;
}

void draw_legend(const Canvas& c, const AxesLayout& l, const Style& st) {
  const Legend& lg = l.legend;
  if (lg.empty()) return;
  const cv::Rect2d box(std::round(l.legend_at.x), std::round(l.legend_at.y), lg.w, lg.h);
  const double x1 = box.x + box.width, y1 = box.y + box.height, lw = st.line;
  c.fill_rect(box.x, box.y, x1, y1, kWhite, l.legend_outside ? 1.0 : 0.9);
  c.fill_rect(box.x, box.y, x1, box.y + lw, kLegendEdge);
  c.fill_rect(box.x, y1 - lw, x1, y1, kLegendEdge);
  c.fill_rect(box.x, box.y, box.x + lw, y1, kLegendEdge);
  c.fill_rect(x1 - lw, box.y, x1, y1, kLegendEdge);
  const Font& f = st.legend;
  const double tx = box.x + st.box_pad + st.swatch + st.swatch_gap;
  for (std::size_t i = 0; i <= lg.texts.size(); ++i) {
    const double cy = box.y + st.box_vpad + (static_cast<double>(i) + 0.5) * st.row;
    if (i < lg.texts.size()) {
      draw_swatch(c, *lg.entries[i], cv::Rect2d(box.x + st.box_pad, cy - f.size * 0.45, st.swatch, f.size * 0.9), st);
      c.text(lg.texts[i], {tx, cy}, 0.0, 0.5, 0.0, f, kTextColour);
    } else if (!lg.more.empty()) {
      c.text(lg.more, {tx, cy}, 0.0, 0.5, 0.0, f, kMutedColour);
    }
  }
}

void draw_axes(const Canvas& c, const AxesSpec& a, const AxesLayout& l, const Style& st) {
  const View v = view_of(l, st);
  const double lw = st.line;
  const double x0 = l.plot.x, y0 = l.plot.y, x1 = l.plot.x + l.plot.width, y1 = l.plot.y + l.plot.height;
  const auto crisp = [lw](double p) { return std::round(p - lw / 2); };  // first pixel of a line centred on p

  if (a.grid) {
    for (const double t : l.yt.at) {
      const double y = crisp(v.py(t));
      if (y > y0 + lw / 2 && y < y1 - 1.5 * lw) c.fill_rect(x0, y, x1, y + lw, kGridColour);
    }
    if (category_count(a) == 0) {
      for (const double t : l.xt.at) {
        const double x = crisp(v.px(t));
        if (x > x0 + lw / 2 && x < x1 - 1.5 * lw) c.fill_rect(x, y0, x + lw, y1, kGridColour);
      }
    }
  }
  draw_series(c, a, v, st);
  if (!l.has_data) {
    c.text("no data", {(x0 + x1) / 2, (y0 + y1) / 2}, 0.5, 0.5, 0.0, st.label, kMutedColour);
  }
  draw_notes(c, a, v, st);

  // frame, ticks and their labels
  c.fill_rect(x0, y0, x1, y0 + lw, kAxisColour);
  c.fill_rect(x0, y1 - lw, x1, y1, kAxisColour);
  c.fill_rect(x0, y0, x0 + lw, y1, kAxisColour);
  c.fill_rect(x1 - lw, y0, x1, y1, kAxisColour);
  const double label_y = y1 + st.tick_len + st.tick_gap;
  for (std::size_t i = 0; i < l.xt.at.size(); ++i) {
    const double px = v.px(l.xt.at[i]);
    c.fill_rect(crisp(px), y1, crisp(px) + lw, y1 + st.tick_len, kAxisColour);
    if (l.xt.angle != 0) {
      c.text(l.xt.labels[i], {px + 0.3 * st.tick.size, label_y}, 1.0, 0.5, l.xt.angle, st.tick, kTextColour);
      continue;
    }
    // wrapped category names: one line under the other
    std::string_view rest = l.xt.labels[i];
    for (double y = label_y; !rest.empty(); y += st.line_step) {
      const std::size_t br = rest.find('\n');
      c.text(std::string(rest.substr(0, br)), {px, y}, 0.5, 0.0, 0.0, st.tick, kTextColour);
      rest = br == std::string_view::npos ? std::string_view() : rest.substr(br + 1);
    }
  }
  for (std::size_t i = 0; i < l.yt.at.size(); ++i) {
    const double py = v.py(l.yt.at[i]);
    c.fill_rect(x0 - st.tick_len, crisp(py), x0, crisp(py) + lw, kAxisColour);
    c.text(l.yt.labels[i], {x0 - st.tick_len - st.tick_gap, py}, 1.0, 0.5, 0.0, st.tick, kTextColour);
  }
  for (const double m : l.yt.minor) {
    const double py = v.py(m);
    c.fill_rect(x0 - st.tick_len * 0.6, crisp(py), x0, crisp(py) + lw, kAxisColour);
  }

  // axis labels and title: centred on the plot, but shortened and shifted so they stay in the cell
  const auto centre = [&](const std::string& text, const Font& f) {
    const double w = measure(text, f).w;
    const double lo = l.cell.x + st.pad + w / 2, hi = l.cell.x + l.cell.width - st.pad - w / 2;
    return lo > hi ? (x0 + x1) / 2 : std::clamp((x0 + x1) / 2, lo, hi);
  };
  if (!a.xlabel.empty()) {
    const std::string text = fit(a.xlabel, l.cell.width - 2 * st.pad, st.label);
    c.text(text, {centre(text, st.label), label_y + l.xt.extent + st.label_gap}, 0.5, 0.0, 0.0, st.label, kTextColour);
  }
  if (!a.ylabel.empty()) {
    const double x = x0 - st.tick_len - st.tick_gap - l.yt.extent - st.label_gap - st.descent(st.label);
    c.text(fit(a.ylabel, l.cell.height - 2 * st.pad, st.label), {x, (y0 + y1) / 2}, 0.5, 1.0, 90.0, st.label,
           kTextColour);
  }
  if (!a.title.empty()) {
    const std::string text = fit(a.title, l.cell.width - 2 * st.pad, st.title);
    c.text(text, {centre(text, st.title), y0 - st.title_gap}, 0.5, 1.0, 0.0, st.title, kTitleColour);
  }
  draw_legend(c, l, st);
}

}  // namespace

// ---- public functions --------------------------------------------------------------------------

Rgba palette(int i) {
  const int n = static_cast<int>(kTab10.size());
  return kTab10[static_cast<std::size_t>(((i % n) + n) % n)];
}

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (lo == hi) return {lo};
  const double span = hi - lo;
  if (!std::isfinite(span)) return {};
  const int most = std::max(target_count, 1) + 1;
  const auto emit = [](double k0, double k1, int mult, int e) {
    std::vector<double> ticks;
    const double step = scaled(mult, e);
    for (double k = k0; k <= k1; ++k) {
      double v = scaled(k * mult, e);
      if (std::abs(v) < 1e-9 * step) v = 0.0;  // no -0 or 1e-17 at zero
      ticks.push_back(v);
    }
    return ticks;
  };
  // the densest 1-2-5 spacing that gives at most `most` ticks, starting a decade below the guess
  int e = static_cast<int>(std::floor(std::log10(span / most))) - 1;
  std::optional<std::array<double, 4>> denser;  // k0, k1, mult, e of the last spacing with too many
  for (int tries = 0; tries < 8; ++tries, ++e) {
    for (const int mult : {1, 2, 5}) {
      const double step = scaled(mult, e);
      const double eps = 1e-9 * step;
      const double k0 = std::ceil((lo - eps) / step), k1 = std::floor((hi + eps) / step);
      if (k1 - k0 + 1 > most) {
        denser = {k0, k1, static_cast<double>(mult), static_cast<double>(e)};
        continue;
      }
      if (k1 >= k0) return emit(k0, k1, mult, e);
      // this spacing leaves no tick in the range at all: better one too many
      if (denser)
        return emit((*denser)[0], (*denser)[1], static_cast<int>((*denser)[2]), static_cast<int>((*denser)[3]));
      return {};
    }
  }
  return {};
}

std::vector<double> log_ticks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (!(lo > 0)) return {};
  if (lo == hi) return {lo};
  const int target = std::max(target_count, 2);
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int decades = e1 - e0 + 1;
  std::vector<double> ticks;
  if (decades >= 3) {
    const int stride = std::max(1, (decades + target - 1) / target);
    for (int e = e0; e <= e1; ++e) {
      if (((e % stride) + stride) % stride == 0) ticks.push_back(scaled(1, e));
    }
    if (ticks.size() >= 2) return ticks;
    ticks.clear();
  }
  for (int e = e0 - 1; e <= e1; ++e) {
    for (const int m : {1, 2, 5}) {
      const double v = scaled(m, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  if (ticks.size() < 3) {
    std::vector<double> linear = nice_ticks(lo, hi, target);
    linear.erase(std::remove_if(linear.begin(), linear.end(), [](double v) { return v <= 0; }), linear.end());
    if (linear.size() > ticks.size()) return linear;
  }
  return ticks;
}

std::vector<std::string> tick_labels(const std::vector<double>& ticks, bool log_axis) {
  std::vector<std::string> out;
  out.reserve(ticks.size());
  if (log_axis) {
    for (const double t : ticks) out.push_back(single_label(t));
    return out;
  }
  double max_abs = 0;
  for (const double t : ticks)
    if (std::isfinite(t)) max_abs = std::max(max_abs, std::abs(t));
  if (max_abs == 0) {
    out.assign(ticks.size(), "0");
    return out;
  }
  if (max_abs >= 1e15 || max_abs < 1e-3) {
    for (const double t : ticks) out.push_back(scientific(t));
    return out;
  }
  if (max_abs >= 1e4) {
    const SiUnit u = si_unit(max_abs);
    std::vector<double> v;
    for (const double t : ticks) v.push_back(t / u.factor);
    const int d = decimals_for(v, 6);
    for (const double x : v) out.push_back(x == 0 ? std::string("0") : fixed(x, d) + u.suffix);
    return out;
  }
  const int d = decimals_for(ticks, 10);
  for (const double t : ticks) out.push_back(fixed(t, d));
  return out;
}

// ---- Axes --------------------------------------------------------------------------------------

Rgba Axes::pick(int colour) {
  return colour < 0 ? palette(next_colour_++) : palette(colour);
}

Series& Axes::add(SeriesKind kind, std::string label, Rgba colour) {
  spec_.touched = true;
  Series& s = spec_.series.emplace_back();
  s.kind = kind;
  s.label = std::move(label);
  s.colour = colour;
  return s;
}

Axes& Axes::title(std::string text) {
  spec_.title = std::move(text);
  spec_.touched = true;
  return *this;
}
Axes& Axes::xlabel(std::string text) {
  spec_.xlabel = std::move(text);
  spec_.touched = true;
  return *this;
}
Axes& Axes::ylabel(std::string text) {
  spec_.ylabel = std::move(text);
  spec_.touched = true;
  return *this;
}
Axes& Axes::xlim(double lo, double hi) {
  if (std::isfinite(lo) && std::isfinite(hi)) spec_.xlim = std::minmax(lo, hi);
  spec_.touched = true;
  return *this;
}
Axes& Axes::ylim(double lo, double hi) {
  if (std::isfinite(lo) && std::isfinite(hi)) spec_.ylim = std::minmax(lo, hi);
  spec_.touched = true;
  return *this;
}
Axes& Axes::log_y(bool on) {
  spec_.log_y = on;
  spec_.touched = true;
  return *this;
}
Axes& Axes::legend(bool on) {
  spec_.legend = on;
  return *this;
}
Axes& Axes::grid(bool on) {
  spec_.grid = on;
  return *this;
}

Axes& Axes::line(const std::vector<double>& x, const std::vector<double>& y, std::string label, int colour,
                 double width, bool dashed) {
  return line(x, y, std::move(label), pick(colour), width, dashed);
}
Axes& Axes::line(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour,
                 double width, bool dashed) {
  HS_ASSERT(x.size() == y.size(), "line: x and y differ in length");
  Series& s = add(SeriesKind::kLine, std::move(label), colour);
  s.x = x, s.y = y, s.width = width, s.dashed = dashed;
  return *this;
}

Axes& Axes::scatter(const std::vector<double>& x, const std::vector<double>& y, std::string label, int colour,
                    double radius) {
  return scatter(x, y, std::move(label), pick(colour), radius);
}
Axes& Axes::scatter(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour,
                    double radius) {
  HS_ASSERT(x.size() == y.size(), "scatter: x and y differ in length");
  Series& s = add(SeriesKind::kScatter, std::move(label), colour);
  s.x = x, s.y = y, s.radius = radius;
  return *this;
}

Axes& Axes::step(const std::vector<double>& x, const std::vector<double>& y, std::string label, int colour) {
  return step(x, y, std::move(label), pick(colour));
}
Axes& Axes::step(const std::vector<double>& x, const std::vector<double>& y, std::string label, Rgba colour) {
  HS_ASSERT(x.size() == y.size(), "step: x and y differ in length");
  Series& s = add(SeriesKind::kStep, std::move(label), colour);
  s.x = x, s.y = y;
  return *this;
}

Axes& Axes::fill_between(const std::vector<double>& x, const std::vector<double>& lo, const std::vector<double>& hi,
                         std::string label, int colour, double alpha) {
  return fill_between(x, lo, hi, std::move(label), pick(colour), alpha);
}
Axes& Axes::fill_between(const std::vector<double>& x, const std::vector<double>& lo, const std::vector<double>& hi,
                         std::string label, Rgba colour, double alpha) {
  HS_ASSERT(x.size() == lo.size() && x.size() == hi.size(), "fill_between: x, lo and hi differ in length");
  Series& s = add(SeriesKind::kBand, std::move(label), colour);
  s.x = x, s.y = lo, s.y2 = hi, s.alpha = std::clamp(alpha, 0.0, 1.0);
  return *this;
}

Axes& Axes::hline(double y, std::string label, int colour, bool dashed) {
  return hline(y, std::move(label), pick(colour), dashed);
}
Axes& Axes::hline(double y, std::string label, Rgba colour, bool dashed) {
  Series& s = add(SeriesKind::kHLine, std::move(label), colour);
  s.y = {y}, s.width = 1.5, s.dashed = dashed;
  return *this;
}
Axes& Axes::vline(double x, std::string label, int colour, bool dashed) {
  return vline(x, std::move(label), pick(colour), dashed);
}
Axes& Axes::vline(double x, std::string label, Rgba colour, bool dashed) {
  Series& s = add(SeriesKind::kVLine, std::move(label), colour);
  s.x = {x}, s.width = 1.5, s.dashed = dashed;
  return *this;
}

Axes& Axes::bars(const std::vector<std::string>& categories, const std::vector<std::vector<double>>& values,
                 const std::vector<std::string>& labels, bool stacked) {
  spec_.categories = categories;
  spec_.stacked = stacked;
  spec_.touched = true;
  for (std::size_t j = 0; j < values.size(); ++j) {
    Series& s = add(SeriesKind::kBars, j < labels.size() ? labels[j] : std::string(), pick(-1));
    s.y = values[j];
  }
  return *this;
}

Axes& Axes::bars(const std::vector<std::string>& categories, const std::vector<std::vector<double>>& values,
                 const std::vector<std::string>& labels, const std::vector<Rgba>& colours, bool stacked) {
  spec_.categories = categories;
  spec_.stacked = stacked;
  spec_.touched = true;
  for (std::size_t j = 0; j < values.size(); ++j) {
    const Rgba colour = j < colours.size() ? colours[j] : pick(-1);
    Series& s = add(SeriesKind::kBars, j < labels.size() ? labels[j] : std::string(), colour);
    s.y = values[j];
  }
  return *this;
}

Axes& Axes::histogram(const std::vector<double>& values, int bins, std::string label, int colour,
                      std::optional<std::pair<double, double>> range) {
  return histogram(values, bins, std::move(label), pick(colour), range);
}
Axes& Axes::histogram(const std::vector<double>& values, int bins, std::string label, Rgba colour,
                      std::optional<std::pair<double, double>> range) {
  HS_ASSERT(bins >= 1 && bins <= 1'000'000, "histogram: bins must be 1 .. 1e6");
  Series& s = add(SeriesKind::kHistogram, std::move(label), colour);
  s.alpha = 0.55;
  s.width = 1.5;
  Range r;
  if (range && std::isfinite(range->first) && std::isfinite(range->second) && range->first != range->second) {
    r.add(range->first);
    r.add(range->second);
  } else {
    for (const double v : values)
      if (std::isfinite(v)) r.add(v);
  }
  if (r.empty()) return *this;  // nothing to count: an empty histogram
  if (r.lo == r.hi) r.lo -= 0.5, r.hi += 0.5;
  const double span = r.hi - r.lo;
  s.x.resize(static_cast<std::size_t>(bins) + 1);
  for (int i = 0; i <= bins; ++i) s.x[static_cast<std::size_t>(i)] = r.lo + span * i / bins;
  s.y.assign(static_cast<std::size_t>(bins), 0.0);
  for (const double v : values) {
    if (!std::isfinite(v) || v < r.lo || v > r.hi) continue;
    const auto i = std::min(static_cast<std::size_t>((v - r.lo) / span * bins), static_cast<std::size_t>(bins) - 1);
    s.y[i] += 1.0;
  }
  return *this;
}

Axes& Axes::text(double x, double y, std::string text) {
  Series& s = add(SeriesKind::kText, {}, kTextColour);
  s.x = {x}, s.y = {y}, s.text = std::move(text);
  return *this;
}

// ---- Figure ------------------------------------------------------------------------------------

Figure::Figure(int width, int height, int rows, int cols) : width_(width), height_(height), rows_(rows), cols_(cols) {
  HS_ASSERT(width > 0 && height > 0 && width <= 16384 && height <= 16384, "figure size must be 1 .. 16384 px");
  HS_ASSERT(rows > 0 && cols > 0 && rows * cols <= 1024, "figure grid must have 1 .. 1024 axes");
  axes_.resize(static_cast<std::size_t>(rows * cols));
}

Axes& Figure::at(int row, int col) {
  HS_ASSERT(row >= 0 && row < rows_ && col >= 0 && col < cols_, "axes index outside the figure's grid");
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}
const Axes& Figure::at(int row, int col) const {
  HS_ASSERT(row >= 0 && row < rows_ && col >= 0 && col < cols_, "axes index outside the figure's grid");
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}

Figure& Figure::title(std::string text) {
  title_ = std::move(text);
  return *this;
}

Figure& Figure::scale(double factor) {
  HS_ASSERT(std::isfinite(factor) && factor > 0.1 && factor < 20, "figure scale must be 0.1 .. 20");
  scale_ = factor;
  return *this;
}

Image Figure::render() const {
  const FigureLayout layout = lay_out(width_, height_, rows_, cols_, scale_, title_, axes_);
  const Style& st = layout.style;
  cv::Mat big(height_ * kSuper, width_ * kSuper, CV_8UC3, scalar(kWhite));
  const Canvas canvas(big);
  if (!title_.empty()) {
    canvas.text(fit(title_, width_ - 2 * st.pad, st.suptitle), {width_ / 2.0, st.pad}, 0.5, 0.0, 0.0, st.suptitle,
                kTitleColour);
  }
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (layout.axes[i].shown) draw_axes(canvas, axes_[i].spec(), layout.axes[i], st);
  }
  cv::Mat small;
  cv::resize(big, small, cv::Size(width_, height_), 0, 0, cv::INTER_AREA);
  Image img(width_, height_, 0xffffffffu);
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* src = small.ptr<std::uint8_t>(y);
    for (int x = 0; x < width_; ++x) {
      std::uint8_t* dst = img.pixel(x, y);
      dst[0] = src[3 * x], dst[1] = src[3 * x + 1], dst[2] = src[3 * x + 2];
    }
  }
  return img;
}

void Figure::save(const std::filesystem::path& png) const {
  write_png(png, render());
}

PixelRect Figure::plot_rect(int row, int col) const {
  HS_ASSERT(row >= 0 && row < rows_ && col >= 0 && col < cols_, "axes index outside the figure's grid");
  const FigureLayout layout = lay_out(width_, height_, rows_, cols_, scale_, title_, axes_);
  const cv::Rect r = layout.axes[static_cast<std::size_t>(row * cols_ + col)].plot;
  return {r.x, r.y, r.width, r.height};
}

}  // namespace hs::viz
