// OTP prediction: one whole reach (a noisy minimum-jerk reach, 30 Hz, 2.5 s of samples) through the
// integrated predictor, per frame, with each fusion, against the thesis's predictor (the end time
// from the extrema alone, no model fit, eq 8.10's blend) in the same run.
#include "harness.hpp"

#include "hs/common/rng.hpp"
#include "hs/prediction/otp.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace hs::bench {
namespace {

constexpr double kRate = 30.0;  // [Hz] the depth camera
constexpr int kFrames = 75;

// Tracked hand positions of a 1.1 s reach from 0.45 s on, with 4 mm of tracker-like noise.
std::vector<Vec3> noisy_reach() {
  const Vec3 a(1.55, 0.15, 0.85), b(0.95, 0.05, 1.05);
  Rng rng(5);
  std::vector<Vec3> out;
  for (int k = 0; k < kFrames; ++k) {
    const double tau = std::clamp((k / kRate - 0.45) / 1.1, 0.0, 1.0);
    out.push_back(a + (b - a) * min_jerk_profile(tau) + Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.004);
  }
  return out;
}

void run_reach(benchmark::State& state, const OtpParams& params) {
  const std::vector<Vec3> hands = noisy_reach();
  auto pred = make_otp_predictor(OtpMethod::kIntegrated, params);
  pred->set_receiver({Vec3(0.44, 0.0, 0.0), 0.0});
  int locked = 0;
  for (auto _ : state) {
    pred->reset();
    pred->initiate(0.0);
    for (int k = 0; k < kFrames; ++k) {
      const OtpPrediction o = pred->update(k / kRate, hands[static_cast<std::size_t>(k)]);
      benchmark::DoNotOptimize(o.integrated_otp);
      locked += o.stage == OtpStage::kLocked;
    }
  }
  if (locked == 0) state.SkipWithError("the reach never locked: not a whole reach");
  state.SetItemsProcessed(state.iterations() * kFrames);
}

void BM_otp_prior(benchmark::State& state) { run_reach(state, OtpParams{}); }
BENCHMARK(BM_otp_prior)->Name("otp_reach_75_frames/prior")->Unit(benchmark::kMicrosecond);

void BM_otp_blend(benchmark::State& state) {
  OtpParams p;
  p.fusion = OtpFusion::kBlend;
  run_reach(state, p);
}
BENCHMARK(BM_otp_blend)->Name("otp_reach_75_frames/blend")->Unit(benchmark::kMicrosecond);

void BM_otp_thesis(benchmark::State& state) {
  OtpParams p;
  p.fusion = OtpFusion::kBlend;
  p.model_fit = false;
  run_reach(state, p);
}
BENCHMARK(BM_otp_thesis)->Name("otp_reach_75_frames/thesis_ref")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hs::bench
