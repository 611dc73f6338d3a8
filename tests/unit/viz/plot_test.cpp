// The 2D plot library: tick values and labels, and rendered pixels (where lines and bars land,
// what is skipped, what empty or odd data gives), PNG output, determinism; plus a demo figure.
#include "hs/viz/plot.hpp"
#include "hs/common/error.hpp"
#include "hs/common/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

namespace hs::viz {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Rgba kRed{220, 20, 20};

bool reddish(const std::uint8_t* p) {
  return p[0] > 150 && p[1] < 110 && p[2] < 110;
}
bool white(const std::uint8_t* p) {
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

// Pixels in [x0, x1) x [y0, y1) for which `pred` holds.
int count(const Image& img, int x0, int y0, int x1, int y1, const std::function<bool(const std::uint8_t*)>& pred) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) n += pred(img.pixel(x, y)) ? 1 : 0;
  return n;
}

// Tick steps are 1, 2 or 5 times a power of ten and uniform.
void expect_nice(const std::vector<double>& t, double lo, double hi) {
  ASSERT_GE(t.size(), 2u);
  const double step = t[1] - t[0];
  const double e = std::floor(std::log10(step) + 1e-9);
  const double m = step / std::pow(10.0, e);
  EXPECT_TRUE(std::abs(m - 1) < 1e-6 || std::abs(m - 2) < 1e-6 || std::abs(m - 5) < 1e-6) << "step " << step;
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9 * step);
  EXPECT_GE(t.front(), lo - 1e-9 * step);
  EXPECT_LE(t.back(), hi + 1e-9 * step);
  EXPECT_LT(t.front() - step, lo);  // no tick left out at either end
  EXPECT_GT(t.back() + step, hi);
}

TEST(PlotTicks, UnitRangeInFifths) {
  const auto t = nice_ticks(0, 1, 5);
  ASSERT_EQ(t.size(), 6u);
  for (int i = 0; i <= 5; ++i) EXPECT_DOUBLE_EQ(t[static_cast<std::size_t>(i)], 0.2 * i);
}

TEST(PlotTicks, SmallRangeUsesHundredths) {
  const auto t = nice_ticks(0.013, 0.087, 5);
  ASSERT_GE(t.size(), 3u);
  const double step = t[1] - t[0];
  EXPECT_TRUE(std::abs(step - 0.01) < 1e-12 || std::abs(step - 0.02) < 1e-12) << step;
  expect_nice(t, 0.013, 0.087);
}

TEST(PlotTicks, StepsAreOneTwoFive) {
  for (const auto& [lo, hi, n] : std::vector<std::tuple<double, double, int>>{
           {-3.7, 12.2, 6}, {0, 2500, 5}, {1e-5, 7e-5, 4}, {-1e6, 3e6, 8}, {99.2, 100.9, 5}, {0, 0.3, 3}}) {
    const auto t = nice_ticks(lo, hi, n);
    expect_nice(t, lo, hi);
    EXPECT_LE(static_cast<int>(t.size()), n + 1);
  }
}

TEST(PlotTicks, ZeroIsExactAndDegenerateInputIsHandled) {
  const auto t = nice_ticks(-0.3, 0.3, 6);
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end());
  for (const double v : t) EXPECT_FALSE(std::signbit(v) && v == 0.0);
  EXPECT_EQ(nice_ticks(2, 2, 5), std::vector<double>{2});
  EXPECT_TRUE(nice_ticks(kNan, 1, 5).empty());
  EXPECT_TRUE(nice_ticks(0, kInf, 5).empty());
  EXPECT_EQ(nice_ticks(1, 0, 5), nice_ticks(0, 1, 5));
}

TEST(PlotTicks, LogTicks) {
  EXPECT_EQ(log_ticks(1, 1000, 5), (std::vector<double>{1, 10, 100, 1000}));
  const auto few = log_ticks(2, 30, 5);  // under two decades: 1-2-5
  EXPECT_EQ(few, (std::vector<double>{2, 5, 10, 20}));
  const auto wide = log_ticks(1e-6, 1e6, 5);  // 13 decades: every third
  ASSERT_GE(wide.size(), 2u);
  EXPECT_LE(wide.size(), 6u);
  EXPECT_NEAR(std::log10(wide[1] / wide[0]), 3.0, 1e-9);
  EXPECT_TRUE(log_ticks(-1, 10, 5).empty());
}

TEST(PlotTicks, Labels) {
  EXPECT_EQ(tick_labels({0, 0.25, 0.5, 0.75, 1}), (std::vector<std::string>{"0.00", "0.25", "0.50", "0.75", "1.00"}));
  EXPECT_EQ(tick_labels(nice_ticks(0, 1, 5)), (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(tick_labels({-10, 0, 10, 20}), (std::vector<std::string>{"-10", "0", "10", "20"}));
  EXPECT_EQ(tick_labels({0, 500, 1000, 1500}), (std::vector<std::string>{"0", "500", "1000", "1500"}));
  EXPECT_EQ(tick_labels({0, 5000, 10000, 15000}), (std::vector<std::string>{"0", "5k", "10k", "15k"}));
  EXPECT_EQ(tick_labels({1e6, 1.5e6, 2e6}), (std::vector<std::string>{"1.0M", "1.5M", "2.0M"}));
  EXPECT_EQ(tick_labels({0, 2e-4, 4e-4, 6e-4}), (std::vector<std::string>{"0", "2e-4", "4e-4", "6e-4"}));
  EXPECT_EQ(tick_labels({0.001, 0.01, 0.1, 1, 10, 100, 1e4}, true),
            (std::vector<std::string>{"1e-3", "0.01", "0.1", "1", "10", "100", "10k"}));
  EXPECT_EQ(tick_labels({-0.2, 0.0, 0.2}), (std::vector<std::string>{"-0.2", "0.0", "0.2"}));
}

TEST(Plot, PaletteCycles) {
  EXPECT_EQ(palette(0), (Rgba{31, 119, 180}));
  EXPECT_EQ(palette(10), palette(0));
  EXPECT_EQ(palette(-1), palette(9));
  EXPECT_NE(palette(0), palette(1));
}

TEST(Plot, ImageHasTheRequestedSizeAndIsOpaqueOnWhite) {
  Figure fig(640, 430);
  fig.at(0, 0).line({0, 1, 2}, {3, 1, 2}, "a").title("size");
  const Image img = fig.render();
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 430);
  EXPECT_EQ(count(img, 0, 0, img.width, img.height, [](const std::uint8_t* p) { return p[3] != 255; }), 0);
  EXPECT_TRUE(white(img.pixel(2, 2)));
  EXPECT_TRUE(white(img.pixel(637, 427)));
}

TEST(Plot, LineRunsAlongTheDiagonal) {
  Figure fig(500, 400);
  fig.at(0, 0).line({0, 1}, {0, 1}, "", kRed).xlim(0, 1).ylim(0, 1).grid(false).title("diagonal");
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  ASSERT_GT(r.width, 300);
  ASSERT_GT(r.height, 250);
  for (double t = 0.05; t <= 0.95; t += 0.05) {
    const int x = r.x + static_cast<int>(t * r.width), y = r.y + static_cast<int>((1 - t) * r.height);
    EXPECT_GT(count(img, x - 2, y - 2, x + 3, y + 3, reddish), 0) << "t=" << t;
  }
  // nothing red in the other two corners of the data area
  EXPECT_EQ(count(img, r.x, r.y, r.x + r.width / 3, r.y + r.height / 3, reddish), 0);
  EXPECT_EQ(count(img, r.x + 2 * r.width / 3, r.y + 2 * r.height / 3, r.x + r.width, r.y + r.height, reddish), 0);
  // and nothing red outside the data area at all
  EXPECT_EQ(count(img, 0, 0, img.width, r.y - 1, reddish), 0);
  EXPECT_EQ(count(img, r.x + r.width + 1, 0, img.width, img.height, reddish), 0);
}

TEST(Plot, BarHeightsHaveTheRatioOfTheirValues) {
  Figure fig(500, 400);
  fig.at(0, 0).bars({"one", "three"}, {{1.0, 3.0}}, {"values"}).grid(false).legend(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const Rgba c = palette(0);
  const auto bar = [&c](const std::uint8_t* p) {
    return std::abs(p[0] - c.r) < 12 && std::abs(p[1] - c.g) < 12 && std::abs(p[2] - c.b) < 12;
  };
  // categories sit at the centres of two equal slots
  const int x1 = r.x + r.width / 4, x3 = r.x + 3 * r.width / 4;
  const int h1 = count(img, x1, r.y, x1 + 1, r.y + r.height, bar);
  const int h3 = count(img, x3, r.y, x3 + 1, r.y + r.height, bar);
  ASSERT_GT(h1, 20);
  EXPECT_NEAR(static_cast<double>(h3) / h1, 3.0, 0.06);
  // bars stand on the bottom of the axes (zero is sticky) and the tall one nearly fills it
  EXPECT_TRUE(bar(img.pixel(x1, r.y + r.height - 3)));
  EXPECT_GT(h3, 0.9 * r.height);
  // no bar colour between the bars
  EXPECT_EQ(count(img, r.x + r.width / 2 - 3, r.y, r.x + r.width / 2 + 3, r.y + r.height, bar), 0);
}

TEST(Plot, StackedBarsAddUp) {
  Figure fig(400, 400);
  fig.at(0, 0).bars({"a"}, {{1.0}, {1.0}}, {"lower", "upper"}, true).grid(false).legend(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const auto near = [](Rgba c) {
    return [c](const std::uint8_t* p) {
      return std::abs(p[0] - c.r) < 12 && std::abs(p[1] - c.g) < 12 && std::abs(p[2] - c.b) < 12;
    };
  };
  const int x = r.x + r.width / 2;
  const int lower = count(img, x, r.y, x + 1, r.y + r.height, near(palette(0)));
  const int upper = count(img, x, r.y, x + 1, r.y + r.height, near(palette(1)));
  ASSERT_GT(lower, 20);
  EXPECT_NEAR(static_cast<double>(upper) / lower, 1.0, 0.05);
  EXPECT_GT(lower + upper, 0.85 * r.height);
}

TEST(Plot, BarsTakeTheirGivenColours) {
  // stacked: the lower series in the given red, the upper in a given green, a third without a
  // colour of its own falls back to the palette; all three add up to the axes height
  constexpr Rgba kGreen{30, 160, 60};
  Figure fig(400, 400);
  fig.at(0, 0)
      .bars({"a", "b"}, {{2.0, 1.0}, {1.0, 1.0}, {1.0, 0.0}}, {"red", "green", "auto"}, {kRed, kGreen}, true)
      .grid(false)
      .legend(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const auto near = [](Rgba c) {
    return [c](const std::uint8_t* p) {
      return std::abs(p[0] - c.r) < 12 && std::abs(p[1] - c.g) < 12 && std::abs(p[2] - c.b) < 12;
    };
  };
  const int xa = r.x + r.width / 4, xb = r.x + 3 * r.width / 4;
  const int red_a = count(img, xa, r.y, xa + 1, r.y + r.height, near(kRed));
  const int green_a = count(img, xa, r.y, xa + 1, r.y + r.height, near(kGreen));
  const int auto_a = count(img, xa, r.y, xa + 1, r.y + r.height, near(palette(0)));
  ASSERT_GT(green_a, 20);
  EXPECT_NEAR(static_cast<double>(red_a) / green_a, 2.0, 0.08);
  EXPECT_NEAR(static_cast<double>(auto_a) / green_a, 1.0, 0.08);
  // the second category: red and green equal, no third bar
  const int red_b = count(img, xb, r.y, xb + 1, r.y + r.height, near(kRed));
  const int green_b = count(img, xb, r.y, xb + 1, r.y + r.height, near(kGreen));
  EXPECT_NEAR(static_cast<double>(red_b) / green_b, 1.0, 0.08);
  EXPECT_EQ(count(img, xb, r.y, xb + 1, r.y + r.height, near(palette(0))), 0);
  // the series keep their colours in the spec
  const AxesSpec& spec = fig.at(0, 0).spec();
  ASSERT_EQ(spec.series.size(), 3u);
  EXPECT_EQ(spec.series[0].colour, kRed);
  EXPECT_EQ(spec.series[1].colour, kGreen);
  EXPECT_EQ(spec.series[2].colour, palette(0));
  EXPECT_TRUE(spec.stacked);
}

TEST(Plot, NonFiniteValuesAreSkipped) {
  std::vector<double> x, y;
  for (int i = 0; i <= 10; ++i) x.push_back(i), y.push_back(i);
  y[5] = kNan;
  y[8] = kInf;  // would stretch the range to infinity if it counted
  Figure fig(500, 400);
  fig.at(0, 0)
      .line(x, y, "", kRed)
      .grid(false)
      .scatter({kNan, 1.0}, {2.0, kNan})
      .fill_between({0, 1, kNan}, {0, kNan, 0}, {1, 1, 1});
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  // automatic range: 0..10 with a 5 % margin on each side
  const auto px = [&r](double v) { return r.x + static_cast<int>((v + 0.5) / 11.0 * r.width); };
  const auto py = [&r](double v) { return r.y + r.height - static_cast<int>((v + 0.5) / 11.0 * r.height); };
  EXPECT_GT(count(img, px(2.5) - 3, py(2.5) - 3, px(2.5) + 4, py(2.5) + 4, reddish), 0);
  EXPECT_GT(count(img, px(6.5) - 3, py(6.5) - 3, px(6.5) + 4, py(6.5) + 4, reddish), 0);
  // the line breaks at the NaN (4..6) and at the infinity (7..9)
  EXPECT_EQ(count(img, px(5) - 3, py(5) - 3, px(5) + 4, py(5) + 4, reddish), 0);
  EXPECT_EQ(count(img, px(8) - 3, py(8) - 3, px(8) + 4, py(8) + 4, reddish), 0);
}

TEST(Plot, EmptyAxesRenderWithTitleAndFrame) {
  Figure fig(600, 300, 1, 2);
  fig.at(0, 0).title("no samples yet").xlabel("t [s]").line({}, {}, "empty");
  // the right-hand axes is never touched: its cell stays blank
  const Image img = fig.render();
  const auto dark = [](const std::uint8_t* p) { return p[0] < 100 && p[1] < 100 && p[2] < 100; };
  const PixelRect r = fig.plot_rect(0, 0);
  EXPECT_GT(count(img, 0, 0, 300, r.y, dark), 30);                             // the title
  EXPECT_GT(count(img, r.x, r.y, r.x + r.width, r.y + 1, dark), r.width / 2);  // the frame
  EXPECT_EQ(count(img, 300, 0, 600, 300, white), 300 * 300);

  Figure nan_only(400, 300);
  nan_only.at(0, 0).line({kNan, kNan}, {kNan, 1}, "nan").log_y().histogram({kNan}, 10, "h");
  EXPECT_EQ(nan_only.render().width, 400);
}

TEST(Plot, ConstantDataGetsARange) {
  Figure fig(500, 400);
  fig.at(0, 0).line({0, 1, 2, 3}, {5, 5, 5, 5}, "", kRed).grid(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const int mid = r.y + r.height / 2;  // constant data sits in the middle of its range
  EXPECT_GT(count(img, r.x + r.width / 2, mid - 3, r.x + r.width / 2 + 1, mid + 4, reddish), 0);

  Figure single(300, 200);
  single.at(0, 0).scatter({1}, {1}).histogram({2, 2, 2}, 5);
  EXPECT_EQ(single.render().height, 200);
}

TEST(Plot, LogYSkipsNonPositiveValues) {
  Figure fig(500, 400);
  fig.at(0, 0).log_y().line({0, 1, 2, 3, 4}, {-1, 0, 1, 10, 100}, "", kRed).grid(false).xlim(-0.2, 4.2);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  // the y range comes from the positive values only (1 .. 100); the line starts at x = 2
  EXPECT_EQ(count(img, r.x, r.y, r.x + r.width / 3, r.y + r.height, reddish), 0);
  EXPECT_GT(count(img, r.x + r.width / 2, r.y, r.x + r.width, r.y + r.height, reddish), 50);
  // equal ratios are equal distances: 1 -> 10 rises as far as 10 -> 100
  const auto row_at = [&](int x) {
    for (int y = r.y; y < r.y + r.height; ++y)
      if (reddish(img.pixel(x, y))) return y;
    return -1;
  };
  const int xa = r.x + static_cast<int>((2.5 + 0.2) / 4.4 * r.width);  // x = 2.5 (margin 0.2)
  const int xb = r.x + static_cast<int>((3.5 + 0.2) / 4.4 * r.width);
  const int xc = r.x + static_cast<int>((2.0 + 0.2) / 4.4 * r.width) + 2;
  ASSERT_GT(row_at(xa), 0);
  ASSERT_GT(row_at(xb), 0);
  ASSERT_GT(row_at(xc), 0);
  EXPECT_LT(row_at(xb), row_at(xa));
  EXPECT_LT(row_at(xa), row_at(xc));
}

TEST(Plot, LegendMovesAwayFromData) {
  // data fills the upper right: the legend goes to another corner
  std::vector<double> x, y;
  for (int i = 0; i < 400; ++i) x.push_back(5 + 5 * (i % 20) / 20.0), y.push_back(5 + 5 * (i / 20) / 20.0);
  Figure fig(500, 400);
  fig.at(0, 0).scatter(x, y, "busy corner", kRed, 4.0).xlim(0, 10).ylim(0, 10).grid(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const auto text = [](const std::uint8_t* p) { return p[0] < 90 && p[1] < 90 && p[2] < 90; };
  const int w = r.width / 3, h = r.height / 6;
  const int upper_left = count(img, r.x + 3, r.y + 3, r.x + w, r.y + h, text);
  const int upper_right = count(img, r.x + r.width - w, r.y + 3, r.x + r.width - 3, r.y + h, text);
  EXPECT_GT(upper_left, 20);
  EXPECT_EQ(upper_right, 0);
}

TEST(Plot, CrowdedAndOddInputsRender) {
  Figure fig(700, 500, 2, 2);
  std::vector<std::string> names;
  std::vector<double> v;
  for (int i = 0; i < 40; ++i) names.push_back("a rather long category name " + std::to_string(i)), v.push_back(i);
  fig.at(0, 0).bars(names, {v, v}, {"x", "y"}).title("forty categories");
  fig.at(0, 1).line({0, 1e300}, {-1e300, 1e300}).xlim(0, 1).ylim(0, 1).text(0.5, 0.5, "angle 30\u00b0 \u00b1 2");
  fig.at(1, 0).step({0, 1, 2}, {1, 2, 1}).vline(kNan).hline(kInf).fill_between({0, 1}, {1, 0}, {2, 3});
  fig.at(1, 1).histogram({1, 2, 3}, 3, "", -1, std::pair{5.0, 1.0}).log_y();
  Figure tiny(60, 40);
  tiny.at(0, 0).title("a title much wider than the figure").line({0, 1}, {0, 1}, "label").xlabel("x").ylabel("y");
  const Image a = fig.render(), b = tiny.render();
  EXPECT_EQ(a.width, 700);
  EXPECT_EQ(b.width, 60);
}

TEST(Plot, DenseLinesKeepTheirExtremes) {
  // 200k samples on a few hundred pixel columns: a single-sample spike must still reach the top
  std::vector<double> x, y;
  for (int i = 0; i < 200000; ++i) x.push_back(i), y.push_back(i == 123457 ? 10.0 : 0.01 * (i % 7));
  Figure fig(500, 400);
  fig.at(0, 0).line(x, y, "", kRed).xlim(0, 199999).ylim(0, 10).grid(false);
  const Image img = fig.render();
  const PixelRect r = fig.plot_rect(0, 0);
  const int spike_x = r.x + static_cast<int>(123457.0 / 199999.0 * r.width);
  EXPECT_GT(count(img, spike_x - 3, r.y, spike_x + 4, r.y + 4, reddish), 0);
  EXPECT_EQ(count(img, r.x, r.y, spike_x - 5, r.y + r.height / 2, reddish), 0);
}

TEST(Plot, RenderingIsDeterministic) {
  const auto make = [] {
    Figure fig(400, 300);
    fig.at(0, 0).line({0, 1, 2}, {1, 3, 2}, "a").scatter({0.5, 1.5}, {2, 2}, "b").hline(2.5, "limit");
    return fig.render();
  };
  EXPECT_EQ(make().rgba, make().rgba);
}

TEST(Plot, SaveWritesAPngOfTheFigureSize) {
  Figure fig(320, 240);
  fig.at(0, 0).line({0, 1}, {1, 0}, "down");
  const auto file = std::filesystem::temp_directory_path() / "hs_plot_roundtrip.png";
  fig.save(file);
  const Image back = read_png(file);
  EXPECT_EQ(back.width, 320);
  EXPECT_EQ(back.height, 240);
  EXPECT_EQ(back.rgba, fig.render().rgba);
  std::filesystem::remove(file);
}

TEST(Plot, SaveToAnUnwritablePathNamesTheFile) {
  Figure fig(100, 100);
  try {
    fig.save("/nonexistent/dir/plot.png");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/plot.png"), std::string::npos) << e.what();
  }
}

TEST(PlotDeathTest, MismatchedLengthsAreAProgrammingError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Axes ax;
  EXPECT_DEATH(ax.line({0, 1}, {0}), "differ in length");
  Figure fig(100, 100, 1, 1);
  EXPECT_DEATH(fig.at(1, 0), "outside");
}

// Not a check of pixels: the figure a person looks at (/tmp/plot_demo.png) to judge the style.
TEST(Plot, DemoFigure) {
  Rng rng(7);
  Figure fig(1000, 700, 2, 2);
  fig.title("Handover evaluation (demo data)");

  std::vector<double> t, force, mean, lo, hi;
  for (int i = 0; i <= 400; ++i) {
    const double s = i * 0.01;
    t.push_back(s);
    mean.push_back(6.0 * std::exp(-std::pow(s - 2.2, 2) / 0.3));
    force.push_back(mean.back() + 0.35 * rng.normal());
    lo.push_back(mean.back() - 0.8);
    hi.push_back(mean.back() + 0.8);
  }
  fig.at(0, 0)
      .title("Wrist force during the transfer")
      .xlabel("time [s]")
      .ylabel("|F| [N]")
      .fill_between(t, lo, hi, "expected band", 0)
      .line(t, force, "measured", 0, 1.5)
      .line(t, mean, "model", 1, 2.0, true)
      .hline(4.0, "release threshold", 3)
      .vline(2.05, "", 7)
      .text(2.1, 6.6, "release");

  std::vector<double> ex, ey, px, py;
  for (int i = 0; i < 150; ++i) {
    ex.push_back(0.45 + 0.12 * rng.normal());
    ey.push_back(0.30 + 0.08 * rng.normal());
    px.push_back(0.62 + 0.10 * rng.normal());
    py.push_back(0.42 + 0.06 * rng.normal());
  }
  fig.at(0, 1)
      .title("Predicted vs. actual transfer point")
      .xlabel("x [m]")
      .ylabel("y [m]")
      .scatter(ex, ey, "early prediction", -1, 3.0)
      .scatter(px, py, "at 80 % of the reach", -1, 3.0);

  fig.at(1, 0)
      .title("Success rate per task")
      .ylabel("success [%]")
      .bars({"random give", "random take", "early take", "pulling take", "final"},
            {{92, 85, 71, 64, 88}, {95, 90, 80, 73, 93}, {97, 94, 86, 82, 96}}, {"baseline", "gaze", "gaze + motion"})
      .ylim(0, 110);

  std::vector<double> a, b;
  for (int i = 0; i < 600; ++i) a.push_back(0.55 + 0.12 * rng.normal()), b.push_back(0.80 + 0.18 * rng.normal());
  fig.at(1, 1)
      .title("Reaction time of the robot")
      .xlabel("reaction time [s]")
      .ylabel("trials")
      .histogram(a, 30, "force detector", -1, std::pair{0.0, 1.6})
      .histogram(b, 30, "visual detector", -1, std::pair{0.0, 1.6})
      .vline(0.55, "median (force)", 0);

  const auto file = std::filesystem::path("/tmp/plot_demo.png");
  fig.save(file);
  EXPECT_EQ(read_png(file).width, 1000);
}

}  // namespace
}  // namespace hs::viz
