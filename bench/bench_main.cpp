// hs_bench: the benchmark cases as a stand-alone program (same cases as `handover-studio bench`).
#include "harness.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return hs::bench::run(HS_DEFAULT_ASSET_ROOT, args);
}
