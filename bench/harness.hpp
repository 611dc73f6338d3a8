// Runs the registered Google Benchmark cases and prints, next to Google Benchmark's own table, a
// comparison of each implementation against the reference measured in the same run. Convention:
// a case is named "<what>/<implementation>", and the reference implementation's name ends in
// "_ref" (e.g. "fk_jacobian/right_arm/hs" against "fk_jacobian/right_arm/kdl_ref").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hs::bench {

/// Where the cases find assets/ (set before running).
const std::filesystem::path& asset_root();
void set_asset_root(const std::filesystem::path& root);

/// Runs the cases selected by Google Benchmark flags (e.g. --benchmark_filter=fk); returns the exit
/// status (2 for bad flags).
int run(const std::filesystem::path& asset_root, const std::vector<std::string>& args);

}  // namespace hs::bench
