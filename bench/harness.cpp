#include "harness.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <unistd.h>
#include <map>

namespace hs::bench {

namespace {

std::filesystem::path g_asset_root = HS_DEFAULT_ASSET_ROOT;

// Google Benchmark's console table plus the ratio table against the references.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  explicit RatioReporter(OutputOptions options) : ConsoleReporter(options) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      const auto slash = name.rfind('/');
      if (slash == std::string::npos) continue;
      const std::string what = name.substr(0, slash);
      const std::string impl = name.substr(slash + 1);
      results_[what][impl] = r.GetAdjustedRealTime();
      units_[what] = r.time_unit;
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    bool header = false;
    for (const auto& [what, impls] : results_) {
      // every implementation against every reference of the case (a case may have several)
      for (const auto& [ref_name, ref_time] : impls) {
        if (!ref_name.ends_with("_ref")) continue;
        if (!header) {
          std::printf("\n%-44s %-34s %14s %14s %10s\n", "CASE", "IMPLEMENTATION", "TIME", "REFERENCE", "SPEED-UP");
          header = true;
        }
        const char* unit = benchmark::GetTimeUnitString(units_[what]);
        for (const auto& [impl, t] : impls) {
          if (impl.ends_with("_ref")) continue;
          std::printf("%-44s %-34s %11.3f %-2s %11.3f %-2s %9.2fx\n", what.c_str(), (impl + " vs " + ref_name).c_str(), t,
                      unit, ref_time, unit, ref_time / t);
        }
      }
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> results_;
  std::map<std::string, benchmark::TimeUnit> units_;
};

}  // namespace

const std::filesystem::path& asset_root() { return g_asset_root; }
void set_asset_root(const std::filesystem::path& root) { g_asset_root = root; }

int run(const std::filesystem::path& root, const std::vector<std::string>& args) {
  set_asset_root(root);
  std::vector<std::string> storage{"handover-studio bench"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  if (benchmark::ReportUnrecognizedArguments(argc, argv.data())) return 2;
  // colour only on a terminal, unless --benchmark_color says otherwise
  bool color = isatty(STDOUT_FILENO) != 0;
  for (const auto& a : args) {
    if (a == "--benchmark_color=false" || a == "--benchmark_color=no") color = false;
    if (a == "--benchmark_color=true" || a == "--benchmark_color=yes") color = true;
  }
  RatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace hs::bench
