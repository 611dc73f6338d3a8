// Transfer detection: the force low-pass (3rd-order Butterworth at 20 Hz, 1 kHz) as the cascade of
// sections the force trigger runs, against the same filter expanded into one direct-form-I difference
// equation; and the 13-sample Savitzky-Golay derivative at 100 Hz as a sliding FIR.
#include "harness.hpp"

#include "hs/common/math.hpp"
#include "hs/common/rng.hpp"
#include "hs/transfer/filters.hpp"
#include "hs/transfer/force_trigger.hpp"

#include <benchmark/benchmark.h>

#include <array>

namespace hs::bench {
namespace {

constexpr double kFtRate = 1000.0;  // [Hz]
constexpr std::size_t kSamples = 4096;

// A wrist force: a slow pull plus sensor noise, sampled at the F/T rate.
std::vector<double> noisy_force() {
  Rng rng(13);
  std::vector<double> x;
  for (std::size_t n = 0; n < kSamples; ++n)
    x.push_back(3.0 * std::sin(2.0 * kPi * 1.5 * static_cast<double>(n) / kFtRate) + rng.normal(0.0, 0.4));
  return x;
}

void BM_butterworth_hs(benchmark::State& state) {
  const std::vector<double> x = noisy_force();
  IirFilter filter(butterworth_lowpass(3, 20.0, kFtRate));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(filter.step(x[k++ & (kSamples - 1)]));
}
BENCHMARK(BM_butterworth_hs)->Name("butterworth3_20hz/sample/hs");

// The textbook form: y[n] = sum_i b_i x[n-i] - sum_{i>=1} a_i y[n-i], one 4-coefficient equation.
void BM_butterworth_direct_form(benchmark::State& state) {
  const std::vector<double> x = noisy_force();
  const auto [bv, av] = to_transfer_function(butterworth_lowpass(3, 20.0, kFtRate));
  if (bv.size() != 4 || av.size() != 4) {
    state.SkipWithError("not a 4-coefficient transfer function");
    return;
  }
  std::array<double, 4> b{}, a{}, xs{}, ys{};  // xs[i] = x[n-i], ys[i] = y[n-i]
  for (std::size_t i = 0; i < 4; ++i) b[i] = bv[i], a[i] = av[i];
  std::size_t k = 0;
  for (auto _ : state) {
    xs[3] = xs[2], xs[2] = xs[1], xs[1] = xs[0];
    ys[3] = ys[2], ys[2] = ys[1], ys[1] = ys[0];
    xs[0] = x[k++ & (kSamples - 1)];
    double y = b[0] * xs[0];
    for (std::size_t i = 1; i < 4; ++i) y += b[i] * xs[i] - a[i] * ys[i];
    ys[0] = y;
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_butterworth_direct_form)->Name("butterworth3_20hz/sample/direct_form_ref");

void BM_sg13_hs(benchmark::State& state) {
  const std::vector<double> x = noisy_force();
  SlidingFir derivative(savitzky_golay(13, 2, 1, 6));
  for (int n = 0; n < derivative.size(); ++n) derivative.push(x[static_cast<std::size_t>(n)]);
  std::size_t k = 0;
  for (auto _ : state) {
    derivative.push(x[k++ & (kSamples - 1)]);
    benchmark::DoNotOptimize(derivative.value());
  }
}
BENCHMARK(BM_sg13_hs)->Name("sg13_derivative/sample/hs");

// The whole force chain per 1 kHz F/T sample: three Butterworth low-passes, and every 10th sample
// the decimated SG derivatives, the arm-motion term and the threshold test.
void BM_force_chain(benchmark::State& state) {
  const std::vector<double> x = noisy_force();
  ForceTrigger trigger(ForceTriggerParams{}, 1000.0);
  trigger.set_joints(VecX::Zero(7));
  trigger.add_command(0.0, VecX::Constant(7, 0.05), 0.25);
  WrenchSample w;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++;
    w.stamp = static_cast<double>(i) * 1e-3;
    w.force = Vec3(x[i & (kSamples - 1)], x[(i + 7) & (kSamples - 1)], 9.0);
    trigger.add_wrench(w);
    if (i % 10 == 9) benchmark::DoNotOptimize(trigger.update(false));
  }
}
BENCHMARK(BM_force_chain)->Name("force_chain/sample/hs");

}  // namespace
}  // namespace hs::bench
