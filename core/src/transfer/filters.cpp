#include "hs/transfer/filters.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"

#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <string>

namespace hs {

namespace {

constexpr int kMaxButterworthOrder = 8;

std::string num(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

// The section's numerator and denominator polynomials in z^-1 at z^-1 = e^{-j omega}, and their
// derivatives sum k c_k z^-k (for the group delay).
struct SectionTerms {
  std::complex<double> b, a, kb, ka;
};

SectionTerms section_terms(const Biquad& s, double omega) {
  const std::complex<double> z1 = std::polar(1.0, -omega), z2 = z1 * z1;
  return {s.b0 + s.b1 * z1 + s.b2 * z2, 1.0 + s.a1 * z1 + s.a2 * z2, s.b1 * z1 + 2.0 * s.b2 * z2,
          s.a1 * z1 + 2.0 * s.a2 * z2};
}

std::vector<double> multiply(const std::vector<double>& p, const std::vector<double>& q) {
  std::vector<double> r(p.size() + q.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  return r;
}

}  // namespace

std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
  if (order < 1 || order > kMaxButterworthOrder)
    throw InputError(
        {"transfer.force.lowpass_order"},
        "Butterworth order " + std::to_string(order) + " is out of range 1.." + std::to_string(kMaxButterworthOrder));
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw InputError({"butterworth_lowpass.rate_hz"}, "sampling rate " + num(rate_hz) + " Hz is not positive");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * rate_hz))
    throw InputError({"transfer.force.lowpass_cutoff"}, "cut-off " + num(cutoff_hz) + " Hz is not in (0, " +
                                                            num(0.5 * rate_hz) + ") Hz, below half the sampling rate " +
                                                            num(rate_hz) + " Hz");
  // pre-warped cut-off, normalised: the bilinear s / W_c = (1 / k) (1 - z^-1) / (1 + z^-1)
  const double k = std::tan(kPi * cutoff_hz / rate_hz);
  const double k2 = k * k;
  std::vector<Biquad> sections;
  // conjugate pole pairs of eq 1 (k and n + 1 - k): 1 / (s^2 + c s + 1) with c = -2 Re p_k
  for (int i = 1; 2 * i <= order; ++i) {
    const std::complex<double> p = std::polar(1.0, kPi * (2.0 * i + order - 1.0) / (2.0 * order));
    const double c = -2.0 * p.real();
    const double a0 = 1.0 + c * k + k2;
    Biquad q{.a1 = 2.0 * (k2 - 1.0) / a0, .a2 = (1.0 - c * k + k2) / a0};
    // b = k^2 / a0 (1, 2, 1) = (1 + a1 + a2) / 4 (1, 2, 1): taken from the rounded denominator, so that
    // the DC gain is 1 to the last bit even when 1 + a1 + a2 is a small difference (low cut-offs)
    const double dc = 1.0 + q.a1 + q.a2;
    q.b0 = q.b2 = 0.25 * dc;
    q.b1 = 0.5 * dc;
    sections.push_back(q);
  }
  // the real pole p = -1 of an odd order, 1 / (s + 1): a1 = (k - 1) / (k + 1), b = k / (1 + k) (1, 1)
  if (order % 2 == 1) {
    const double a1 = (k - 1.0) / (k + 1.0);
    sections.push_back({.b0 = 0.5 * (1.0 + a1), .b1 = 0.5 * (1.0 + a1), .b2 = 0.0, .a1 = a1, .a2 = 0.0});
  }
  return sections;
}

std::complex<double> frequency_response(const std::vector<Biquad>& sections, double f_hz, double rate_hz) {
  const double omega = 2.0 * kPi * f_hz / rate_hz;
  std::complex<double> h = 1.0;
  for (const Biquad& s : sections) {
    const SectionTerms t = section_terms(s, omega);
    h *= t.b / t.a;
  }
  return h;
}

double group_delay(const std::vector<Biquad>& sections, double f_hz, double rate_hz) {
  const double omega = 2.0 * kPi * f_hz / rate_hz;
  double samples = 0.0;
  for (const Biquad& s : sections) {
    const SectionTerms t = section_terms(s, omega);
    samples += (t.kb / t.b).real() - (t.ka / t.a).real();
  }
  return samples / rate_hz;
}

std::pair<std::vector<double>, std::vector<double>> to_transfer_function(const std::vector<Biquad>& sections) {
  std::vector<double> b{1.0}, a{1.0};
  for (const Biquad& s : sections) {
    const bool first_order = s.b2 == 0.0 && s.a2 == 0.0;
    b = multiply(b, first_order ? std::vector<double>{s.b0, s.b1} : std::vector<double>{s.b0, s.b1, s.b2});
    a = multiply(a, first_order ? std::vector<double>{1.0, s.a1} : std::vector<double>{1.0, s.a1, s.a2});
  }
  return {b, a};
}

IirFilter::IirFilter(std::vector<Biquad> sections) : sections_(std::move(sections)), state_(sections_.size()) {}

double IirFilter::step(double x) {
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Biquad& c = sections_[i];
    State& s = state_[i];
    const double y = c.b0 * x + s.s1;
    s.s1 = c.b1 * x - c.a1 * y + s.s2;
    s.s2 = c.b2 * x - c.a2 * y;
    x = y;
  }
  return x;
}

void IirFilter::reset(double x) {
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const Biquad& c = sections_[i];
    State& s = state_[i];
    const double den = 1.0 + c.a1 + c.a2;
    if (den == 0.0) {
      s = {};
      x = 0.0;
      continue;
    }
    // the fixed point of step() for the constant input x: y = (b0 + b1 + b2) / (1 + a1 + a2) x
    const double y = (c.b0 + c.b1 + c.b2) / den * x;
    s.s2 = c.b2 * x - c.a2 * y;
    s.s1 = c.b1 * x - c.a1 * y + s.s2;
    x = y;
  }
}

std::vector<double> savitzky_golay(int window, int order, int derivative, int at) {
  if (window < 1 || window % 2 == 0)
    throw InputError({"transfer.force.sg_window"},
                     "Savitzky-Golay window " + std::to_string(window) + " is not a positive odd number of samples");
  if (order < 0 || order >= window)
    throw InputError({"transfer.force.sg_order"}, "Savitzky-Golay order " + std::to_string(order) + " is not in 0.." +
                                                      std::to_string(window - 1) + " (below the window " +
                                                      std::to_string(window) + ")");
  if (derivative < 0 || derivative > order)
    throw InputError({"savitzky_golay.derivative"}, "Savitzky-Golay derivative " + std::to_string(derivative) +
                                                        " is not in 0.." + std::to_string(order) + " (the order)");
  if (at < 0 || at >= window)
    throw InputError({"savitzky_golay.at"}, "Savitzky-Golay evaluation index " + std::to_string(at) +
                                                " is outside the window 0.." + std::to_string(window - 1));
  // eq 3 with the abscissae centred (t = i - c) for conditioning: the fit's coefficients are
  // (A^T A)^-1 A^T x = R^-1 Q^T x, the derivative at t0 is v^T of them, so w = Q R^-T v.
  const int m = order + 1;
  const double centre = 0.5 * (window - 1);
  MatX a(window, m);
  for (int i = 0; i < window; ++i) {
    double p = 1.0;
    for (int j = 0; j < m; ++j, p *= i - centre) a(i, j) = p;
  }
  const double t0 = at - centre;
  VecX v = VecX::Zero(m);
  for (int j = derivative; j < m; ++j) {
    double falling = 1.0;  // j! / (j - d)!
    for (int l = 0; l < derivative; ++l) falling *= j - l;
    v[j] = falling * std::pow(t0, j - derivative);
  }
  const Eigen::HouseholderQR<MatX> qr(a);
  const auto r = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const VecX y = r.transpose().solve(v);
  const VecX w = qr.householderQ() * (MatX(window, m).setIdentity() * y);
  return {w.data(), w.data() + window};
}

SlidingFir::SlidingFir(std::vector<double> weights) : weights_(std::move(weights)), buffer_(weights_.size(), 0.0) {
  HS_ASSERT(!weights_.empty(), "a sliding FIR needs at least one weight");
}

void SlidingFir::push(double x) {
  if (weights_.empty()) return;
  buffer_[static_cast<std::size_t>(head_)] = x;
  head_ = head_ + 1 == size() ? 0 : head_ + 1;
  if (count_ < size()) ++count_;
}

double SlidingFir::value() const {
  HS_ASSERT(ready(), "sliding FIR value before its window is full");
  // oldest first: buffer_[head_ .. size), then buffer_[0 .. head_)
  const std::size_t n = weights_.size(), h = static_cast<std::size_t>(head_);
  double sum = 0.0;
  for (std::size_t i = h; i < n; ++i) sum += weights_[i - h] * buffer_[i];
  for (std::size_t i = 0; i < h; ++i) sum += weights_[n - h + i] * buffer_[i];
  return sum;
}

void SlidingFir::reset() {
  head_ = 0;
  count_ = 0;
}

}  // namespace hs
