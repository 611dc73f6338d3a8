#include "commands.hpp"

#include "hs/common/error.hpp"
#include "hs/common/text.hpp"
#include "hs/params/yaml.hpp"

#include <sstream>

namespace hs::app {

std::filesystem::path Context::resolve(const std::filesystem::path& p) const {
  return p.is_absolute() ? p : asset_root / p;
}

void Context::load_params() {
  if (params_file) params = load_params_file(*params_file, registry, params);
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option, const std::string& expected) {
  std::vector<double> values;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const auto x = parse_number(item);
    if (!x) throw InputError({option}, "'" + item + "' is not a number (expected " + expected + ")");
    values.push_back(*x);
  }
  return values;
}

}  // namespace hs::app
