// The force-chain filters: the Butterworth design against its closed-form magnitude and delay, the
// running filter against the design, the Savitzky-Golay weights against the thesis's k / 182 and exact
// polynomial derivatives, the sliding FIR against a naive dot product.
#include "hs/transfer/filters.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"
#include "hs/common/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>

namespace hs {
namespace {

constexpr double kFtRate = 1000.0;  // [Hz] the F/T sampling rate
constexpr double kCutoff = 20.0;    // [Hz] the force low-pass

// eq 2: the magnitude of the bilinear-transformed Butterworth, exact for the pre-warped design
double bilinear_butterworth_magnitude(int order, double f, double fc, double rate) {
  const double r = std::tan(kPi * f / rate) / std::tan(kPi * fc / rate);
  return 1.0 / std::sqrt(1.0 + std::pow(r, 2.0 * order));
}

// The analog prototype's DC group delay sum_k -Re p_k / |p_k|^2 = 1 / sin(pi / 2n) over the pre-warped
// cut-off; the bilinear map omega_a = 2 rate tan(omega / 2 rate) has slope 1 at DC, so it carries over.
double butterworth_dc_delay(int order, double fc, double rate) {
  double sum = 0.0;
  for (int k = 1; k <= order; ++k) sum += std::sin(kPi * (2.0 * k - 1.0) / (2.0 * order));
  return sum / (2.0 * rate * std::tan(kPi * fc / rate));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Butterworth, ThirdOrderAt20HzHasUnityDcAndTheMinus3dBPoint) {
  const auto s = butterworth_lowpass(3, kCutoff, kFtRate);
  ASSERT_EQ(s.size(), 2u);  // one pole pair, one real pole
  EXPECT_EQ(s[1].b2, 0.0);
  EXPECT_EQ(s[1].a2, 0.0);
  EXPECT_NEAR(std::abs(frequency_response(s, 0.0, kFtRate)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(frequency_response(s, kCutoff, kFtRate)), 1.0 / std::sqrt(2.0), 1e-9);
  // the zeros of the bilinear transform sit at Nyquist
  EXPECT_LT(std::abs(frequency_response(s, 0.5 * kFtRate, kFtRate)), 1e-12);
}

TEST(Butterworth, MagnitudeIsTheClosedFormAndMonotonic) {
  const auto s = butterworth_lowpass(3, kCutoff, kFtRate);
  double previous = 1.0;
  for (int i = 0; i <= 5000; ++i) {
    const double f = 0.5 * kFtRate * i / 5000.0;
    const double h = std::abs(frequency_response(s, f, kFtRate));
    EXPECT_LE(h, 1.0 + 1e-12) << f << " Hz";
    EXPECT_LE(h, previous + 1e-15) << f << " Hz: maximally flat, no ripple";
    EXPECT_NEAR(h, bilinear_butterworth_magnitude(3, f, kCutoff, kFtRate), 1e-9) << f << " Hz";
    previous = h;
  }
  const double db100 = 20.0 * std::log10(std::abs(frequency_response(s, 100.0, kFtRate)));
  const double db50 = 20.0 * std::log10(std::abs(frequency_response(s, 50.0, kFtRate)));
  std::printf("3rd-order Butterworth 20 Hz at 1 kHz: %.3f dB at 100 Hz, %.3f dB at 50 Hz\n", db100, db50);
  EXPECT_NEAR(db100, 10.0 * std::log10(1.0 / (1.0 + std::pow(std::tan(0.1 * kPi) / std::tan(0.02 * kPi), 6.0))), 1e-9);
  EXPECT_NEAR(db100, -42.78, 0.01);
  EXPECT_NEAR(db50, -24.07, 0.01);
}

TEST(Butterworth, DcGroupDelayIsTheAnalogPrototypes) {
  const auto s = butterworth_lowpass(3, kCutoff, kFtRate);
  const double tau = group_delay(s, 0.0, kFtRate);
  std::printf("3rd-order Butterworth 20 Hz at 1 kHz: DC group delay %.4f ms (2 / (2 pi fc) = %.4f ms)\n", tau * 1e3,
              2e3 / (2.0 * kPi * kCutoff));
  // order 3: -Re p_k = 1/2, 1, 1/2: tau(0) = 2 / W_c, W_c = 2 rate tan(pi fc / rate) = 125.83 rad/s
  EXPECT_NEAR(tau, 2.0 / (2.0 * kFtRate * std::tan(kPi * kCutoff / kFtRate)), 1e-6);
  EXPECT_NEAR(tau, butterworth_dc_delay(3, kCutoff, kFtRate), 1e-9);
  EXPECT_NEAR(tau, 0.015894, 1e-6);
  // and the analytic delay against a central difference of the phase, at DC and in the band
  for (double f : {0.0, 5.0, 20.0, 60.0}) {
    const double df = 1e-3;
    const double dphi = std::arg(frequency_response(s, f + df, kFtRate) / frequency_response(s, f - df, kFtRate));
    EXPECT_NEAR(group_delay(s, f, kFtRate), -dphi / (2.0 * kPi * 2.0 * df), 1e-7) << f << " Hz";
  }
}

TEST(Butterworth, EveryOrderAndCutoffHitsItsDesignPoints) {
  for (int order = 1; order <= 8; ++order) {
    for (double fc : {1.0, 5.0, 20.0, 100.0, 250.0, 450.0}) {
      const auto s = butterworth_lowpass(order, fc, kFtRate);
      EXPECT_EQ(s.size(), static_cast<std::size_t>((order + 1) / 2));
      EXPECT_NEAR(std::abs(frequency_response(s, 0.0, kFtRate)), 1.0, 1e-12) << order << " " << fc;
      EXPECT_NEAR(std::abs(frequency_response(s, fc, kFtRate)), 1.0 / std::sqrt(2.0), 1e-9) << order << " " << fc;
      for (double f : {0.3 * fc, 0.9 * fc, 0.5 * (fc + 0.5 * kFtRate)})
        EXPECT_NEAR(std::abs(frequency_response(s, f, kFtRate)), bilinear_butterworth_magnitude(order, f, fc, kFtRate),
                    1e-9)
            << order << " " << fc << " " << f;
      EXPECT_NEAR(group_delay(s, 0.0, kFtRate), butterworth_dc_delay(order, fc, kFtRate), 1e-9) << order << " " << fc;
    }
  }
}

TEST(Butterworth, BadArgumentsThrowNamingTheProblem) {
  EXPECT_NE(error_of([] { butterworth_lowpass(0, 20, 1000); }).find("order 0 is out of range 1..8"), std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(9, 20, 1000); }).find("transfer.force.lowpass_order"), std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(3, 0, 1000); }).find("cut-off 0 Hz is not in (0, 500) Hz"),
            std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(3, 500, 1000); }).find("transfer.force.lowpass_cutoff"),
            std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(3, -5, 1000); }).find("cut-off -5 Hz"), std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(3, NAN, 1000); }).find("cut-off"), std::string::npos);
  EXPECT_NE(error_of([] { butterworth_lowpass(3, 20, 0); }).find("sampling rate 0 Hz is not positive"),
            std::string::npos);
}

TEST(Butterworth, ExpandedTransferFunctionFiltersLikeTheCascade) {
  const auto s = butterworth_lowpass(3, kCutoff, kFtRate);
  const auto [b, a] = to_transfer_function(s);
  ASSERT_EQ(b.size(), 4u);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0], 1.0);
  // unity DC gain, and the zeros (1 + z^-1)^3: b proportional to 1 3 3 1
  EXPECT_NEAR(std::accumulate(b.begin(), b.end(), 0.0) / std::accumulate(a.begin(), a.end(), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(b[1] / b[0], 3.0, 1e-12);
  EXPECT_NEAR(b[2] / b[0], 3.0, 1e-12);
  EXPECT_NEAR(b[3] / b[0], 1.0, 1e-12);
  IirFilter cascade(s);
  double x_hist[4] = {}, y_hist[4] = {};
  Rng rng(3);
  for (int n = 0; n < 1000; ++n) {
    const double x = 5.0 + 2.0 * std::sin(2.0 * kPi * 3.0 * n / kFtRate) + rng.normal(0.0, 0.5);
    for (int i = 3; i > 0; --i) x_hist[i] = x_hist[i - 1], y_hist[i] = y_hist[i - 1];
    x_hist[0] = x;
    double y = 0.0;
    for (int i = 0; i < 4; ++i) y += b[static_cast<std::size_t>(i)] * x_hist[i];
    for (int i = 1; i < 4; ++i) y -= a[static_cast<std::size_t>(i)] * y_hist[i];
    y_hist[0] = y;
    ASSERT_NEAR(cascade.step(x), y, 1e-9) << "sample " << n;
  }
}

TEST(IirFilter, StepResponseConvergesToOne) {
  IirFilter f(butterworth_lowpass(3, kCutoff, kFtRate));
  EXPECT_EQ(f.sections().size(), 2u);
  double peak = 0.0, y = 0.0;
  for (int n = 0; n < 1000; ++n) {
    y = f.step(1.0);
    peak = std::max(peak, y);
  }
  EXPECT_NEAR(y, 1.0, 1e-12);
  // the 3rd-order Butterworth's overshoot (analog: 8.15 %)
  std::printf("3rd-order Butterworth 20 Hz step overshoot: %.3f %%\n", 100.0 * (peak - 1.0));
  EXPECT_NEAR(peak, 1.0815, 0.002);
}

TEST(IirFilter, SinusoidInSteadyStateHasTheDesignAmplitudeAndPhase) {
  const auto s = butterworth_lowpass(3, kCutoff, kFtRate);
  for (double f : {5.0, 100.0}) {
    IirFilter filter(s);
    const double omega = 2.0 * kPi * f / kFtRate;
    for (int n = 0; n < 2000; ++n) filter.step(std::sin(omega * n));  // 2 s: transients decay as e^-63 per s
    // project one second (a whole number of periods) onto sin and cos
    double in_phase = 0.0, quadrature = 0.0;
    const int samples = 1000;
    for (int n = 2000; n < 2000 + samples; ++n) {
      const double y = filter.step(std::sin(omega * n));
      in_phase += 2.0 * y * std::sin(omega * n) / samples;
      quadrature += 2.0 * y * std::cos(omega * n) / samples;
    }
    const std::complex<double> h = frequency_response(s, f, kFtRate);
    EXPECT_NEAR(std::hypot(in_phase, quadrature), std::abs(h), 1e-3) << f << " Hz";
    EXPECT_NEAR(std::hypot(in_phase, quadrature) / std::abs(h), 1.0, 1e-9) << f << " Hz";
    EXPECT_NEAR(std::atan2(quadrature, in_phase), std::arg(h), 1e-9) << f << " Hz";
  }
}

TEST(IirFilter, ResetStartsInTheSteadyState) {
  for (int order : {1, 2, 3, 8}) {
    IirFilter f(butterworth_lowpass(order, kCutoff, kFtRate));
    f.reset(7.25);
    for (int n = 0; n < 100; ++n) ASSERT_NEAR(f.step(7.25), 7.25, 1e-12) << order << " sample " << n;
    f.reset(-3.0);
    for (int n = 0; n < 100; ++n) ASSERT_NEAR(f.step(-3.0), -3.0, 1e-12) << order << " sample " << n;
  }
  // a default filter passes its input through
  IirFilter identity;
  EXPECT_EQ(identity.step(4.5), 4.5);
}

TEST(SavitzkyGolay, ThesisDerivativeIsKOver182) {
  for (int order : {1, 2}) {
    const auto w = savitzky_golay(13, order, 1, 6);
    ASSERT_EQ(w.size(), 13u);
    for (int k = -6; k <= 6; ++k)
      EXPECT_NEAR(w[static_cast<std::size_t>(k + 6)], k / 182.0, 1e-12) << order << " " << k;
  }
}

TEST(SavitzkyGolay, DerivativesAreExactOnPolynomialsOfTheOrder) {
  Rng rng(5);
  const double dt = 0.01;  // 100 Hz
  for (int order : {3, 4}) {
    for (int at : {6, 12}) {
      const auto w = savitzky_golay(13, order, 1, at);
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<double> c(static_cast<std::size_t>(order + 1));
        for (double& ci : c) ci = rng.uniform(-3.0, 3.0);
        const double t_start = rng.uniform(-1.0, 1.0);
        auto p = [&](double t) {
          double v = 0.0;
          for (std::size_t j = c.size(); j-- > 0;) v = v * t + c[j];
          return v;
        };
        auto dp = [&](double t) {
          double v = 0.0;
          for (std::size_t j = c.size(); j-- > 1;) v = v * t + static_cast<double>(j) * c[j];
          return v;
        };
        double estimate = 0.0;
        for (int i = 0; i < 13; ++i) estimate += w[static_cast<std::size_t>(i)] * p(t_start + i * dt);
        estimate /= dt;
        const double exact = dp(t_start + at * dt);
        EXPECT_NEAR(estimate, exact, 1e-9 * std::max(1.0, std::abs(exact))) << order << " at " << at;
      }
    }
  }
  // and the second derivative of a cubic at the centre
  const auto w2 = savitzky_golay(13, 3, 2, 6);
  double estimate = 0.0;
  for (int i = 0; i < 13; ++i) {
    const double t = i - 6.0;
    estimate += w2[static_cast<std::size_t>(i)] * (0.5 * t * t * t - 2.0 * t * t + t + 4.0);
  }
  EXPECT_NEAR(estimate, -4.0, 1e-9);
}

TEST(SavitzkyGolay, SmoothingSumsToOneDerivativesToZero) {
  for (int window : {5, 13, 31}) {
    for (int order = 0; order < std::min(window, 6); ++order) {
      for (int at : {0, window / 2, window - 1}) {
        const auto s = savitzky_golay(window, order, 0, at);
        EXPECT_NEAR(std::accumulate(s.begin(), s.end(), 0.0), 1.0, 1e-10) << window << " " << order << " " << at;
        if (order >= 1) {
          const auto d = savitzky_golay(window, order, 1, at);
          EXPECT_NEAR(std::accumulate(d.begin(), d.end(), 0.0), 0.0, 1e-10) << window << " " << order << " " << at;
        }
      }
    }
  }
  // order 0 smoothing is the plain average
  for (double w : savitzky_golay(7, 0, 0, 3)) EXPECT_NEAR(w, 1.0 / 7.0, 1e-14);
}

TEST(SavitzkyGolay, BadArgumentsThrow) {
  EXPECT_NE(error_of([] { savitzky_golay(12, 2, 1, 6); }).find("window 12 is not a positive odd"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(-1, 0, 0, 0); }).find("transfer.force.sg_window"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(5, 5, 1, 2); }).find("order 5 is not in 0..4"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(5, -1, 0, 2); }).find("transfer.force.sg_order"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(13, 2, 3, 6); }).find("derivative 3 is not in 0..2"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(13, 2, -1, 6); }).find("derivative -1"), std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(13, 2, 1, 13); }).find("index 13 is outside the window 0..12"),
            std::string::npos);
  EXPECT_NE(error_of([] { savitzky_golay(13, 2, 1, -1); }).find("savitzky_golay.at"), std::string::npos);
}

TEST(SlidingFir, IsTheDotProductOverTheLastSamples) {
  const std::vector<double> w = savitzky_golay(13, 2, 1, 6);
  SlidingFir fir(w);
  EXPECT_EQ(fir.size(), 13);
  Rng rng(9);
  std::vector<double> x;
  for (int n = 0; n < 100; ++n) {
    x.push_back(rng.uniform(-10.0, 10.0));
    fir.push(x.back());
    if (n < 12) {
      EXPECT_FALSE(fir.ready()) << n;
      continue;
    }
    ASSERT_TRUE(fir.ready()) << n;
    double naive = 0.0;
    for (int i = 0; i < 13; ++i) naive += w[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(n - 12 + i)];
    EXPECT_NEAR(fir.value(), naive, 1e-12) << n;
  }
  fir.reset();
  EXPECT_FALSE(fir.ready());
  for (int n = 0; n < 13; ++n) fir.push(2.0 * n);  // a ramp of slope 2 per sample
  ASSERT_TRUE(fir.ready());
  EXPECT_NEAR(fir.value(), 2.0, 1e-12);
}

TEST(SlidingFir, SlidingAverage) {
  SlidingFir avg(std::vector<double>(30, 1.0 / 30.0));
  for (int n = 0; n < 29; ++n) avg.push(1.0);
  EXPECT_FALSE(avg.ready());
  avg.push(1.0);
  ASSERT_TRUE(avg.ready());
  EXPECT_NEAR(avg.value(), 1.0, 1e-12);
  for (int n = 0; n < 15; ++n) avg.push(0.0);
  EXPECT_NEAR(avg.value(), 0.5, 1e-12);
}

}  // namespace
}  // namespace hs
