// The signal filters of the force trigger (HANDOVER.md §8, thesis 9.2.3.2): the wrist F/T forces,
// sampled at 1 kHz, are low-passed by a 3rd-order Butterworth at 20 Hz (`butterworth_lowpass`,
// run by an `IirFilter`), taken at the 100 Hz processing rate, and differentiated by a 13-sample
// Savitzky-Golay derivative (`savitzky_golay`, run by a `SlidingFir`; the thesis's k / 182 weights).
// Everything here is designed from its parameters at run time: no tabulated coefficients.
//
// What the chain costs in delay, at the defaults (the trigger fires this much after the force):
//   Butterworth group delay at DC   tau(0) = 1 / (sin(pi / 2n) * W_c),  W_c = 2 rate tan(pi f_c / rate)
//                                   (analog prototype, eq (1) below; the bilinear transform keeps it at DC)
//                                   n = 3, f_c = 20 Hz, 1 kHz: 2 / W_c = 15.9 ms
//   SG derivative at the centre     (window - 1) / 2 samples (linear phase): 6 samples at 100 Hz = 60 ms
//   SG derivative at the newest     no delay, but a noisier and less damped estimate
// and in attenuation: taking the 1 kHz stream at 100 Hz folds everything above 50 Hz back into the
// band; the low-pass damps it by 24 dB at 50 Hz and 42.8 dB at 100 Hz (eq (2)).
//
// Equations named below:
//   (1) analog Butterworth prototype poles  p_k = exp(j pi (2k + n - 1) / (2n)),  k = 1..n
//   (2) bilinear Butterworth magnitude      |H(f)|^2 = 1 / (1 + (tan(pi f / rate) / tan(pi f_c / rate))^(2n))
//   (3) Savitzky-Golay weights              w = A (A^T A)^-1 v,  A_ij = (i - c)^j,  v_j = d/dt^d t^j at t = at - c
#pragma once

#include <complex>
#include <utility>
#include <vector>

namespace hs {

/// One second-order section: y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x; a first-order
/// section has b2 = a2 = 0.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// Digital Butterworth low-pass of `order` (1..8) with its -3 dB point at `cutoff_hz`, sampled at
/// `rate_hz` (the F/T low-pass: order 3, 20 Hz, 1 kHz). The analog prototype's poles (eq 1), the
/// cut-off pre-warped to W_c = 2 rate tan(pi f_c / rate) so that the digital -3 dB point lands exactly on
/// f_c, the bilinear transform s = 2 rate (1 - z^-1) / (1 + z^-1); as a cascade of second-order sections,
/// one per conjugate pole pair (plus one first-order section for the real pole of an odd order), each
/// with unity gain at DC and its zeros at z = -1. Magnitude: eq 2 (maximally flat, monotonic, no ripple).
/// Throws InputError when the order is out of range or the cut-off is not in (0, rate / 2); the places
/// name the transfer.force parameter the argument comes from (or the argument itself).
std::vector<Biquad> butterworth_lowpass(int order, double cutoff_hz, double rate_hz);

/// H(e^{j 2 pi f / rate}) of a cascade (negative f gives the conjugate).
std::complex<double> frequency_response(const std::vector<Biquad>& sections, double f_hz, double rate_hz);

/// Group delay -d arg H / d omega [s] of a cascade at f, analytically per section: for a polynomial
/// P(z^-1) = sum c_k z^-k the delay is Re(sum k c_k z^-k / P) samples, numerator minus denominator.
/// Undefined (NaN) where a zero lies on the unit circle, e.g. at rate / 2 for a low-pass.
double group_delay(const std::vector<Biquad>& sections, double f_hz, double rate_hz);

/// The cascade expanded into one transfer function B(z^-1) / A(z^-1): {b, a}, coefficients of z^0,
/// z^-1, ..., with a[0] = 1 and equal lengths (order + 1 for a Butterworth low-pass: first-order
/// sections count as first order). For references and analysis only: the expanded direct form is
/// badly conditioned for high orders or low cut-offs, which is why the filter runs as a cascade.
std::pair<std::vector<double>, std::vector<double>> to_transfer_function(const std::vector<Biquad>& sections);

/// The cascade running on a stream, one sample per `step` (the 1 kHz force low-pass): transposed direct
/// form II per section, two state values each. A default-constructed filter passes its input through.
class IirFilter {
 public:
  IirFilter() = default;
  explicit IirFilter(std::vector<Biquad> sections);

  /// Filters one sample.
  double step(double x);
  /// Starts in the steady state of a constant input x (no start-up transient: a constant input x then
  /// gives the output DC gain * x from the first sample; x for a low-pass). Sections with a pole at
  /// z = 1 (no finite DC gain) start at rest.
  void reset(double x);
  const std::vector<Biquad>& sections() const { return sections_; }

 private:
  struct State {
    double s1 = 0, s2 = 0;
  };
  std::vector<Biquad> sections_;
  std::vector<State> state_;
};

/// Savitzky-Golay weights for the `derivative`-th derivative (0 = smoothing, 1 = first derivative) of a
/// least-squares polynomial of `order` over `window` (odd, > order) equally spaced samples, evaluated at
/// sample index `at` (0 = oldest, window - 1 = newest; window / 2 = the centre), per sample spacing
/// (divide by dt^derivative for per-second units), by least squares on the Vandermonde matrix (eq 3, by QR).
/// Exact for polynomials up to `order`. At the centre the weights are (anti)symmetric, so the estimate is
/// linear-phase and (window - 1) / 2 samples late: 60 ms for the thesis's 13 samples at 100 Hz. Example:
/// window 13, order 1 or 2, derivative 1, at 6 gives k / 182, k = -6..6 (the thesis module). Throws
/// InputError on bad arguments (even or too small window, order < 0 or >= window, derivative < 0 or
/// > order, at outside the window).
std::vector<double> savitzky_golay(int window, int order, int derivative, int at);

/// A sliding FIR over the last weights.size() samples, oldest first (the SG derivative at 100 Hz, or a
/// sliding average): value() = sum_i w_i x_i once full, from a ring buffer, O(window) per value (no
/// running sum, so no drift).
class SlidingFir {
 public:
  SlidingFir() = default;
  /// `weights`: oldest sample first, e.g. from `savitzky_golay`; not empty.
  explicit SlidingFir(std::vector<double> weights);

  void push(double x);
  /// True once size() samples were pushed since construction or reset.
  bool ready() const { return count_ >= size(); }
  /// sum_i w_i x_i over the last size() samples, oldest first; only when ready() (asserted).
  double value() const;
  /// Forgets the samples (not ready again until the window is full).
  void reset();
  int size() const { return static_cast<int>(weights_.size()); }

 private:
  std::vector<double> weights_;
  std::vector<double> buffer_;  // ring: buffer_[head_] is the oldest sample once full
  int head_ = 0;                // where the next sample goes
  int count_ = 0;               // samples pushed, saturating at size()
};

}  // namespace hs
