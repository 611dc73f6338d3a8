#include "commands.hpp"

#include "hs/params/yaml.hpp"

namespace hs::app {

std::filesystem::path Context::resolve(const std::filesystem::path& p) const {
  return p.is_absolute() ? p : asset_root / p;
}

void Context::load_params() {
  if (params_file) params = load_params_file(*params_file, registry, params);
}

}  // namespace hs::app
