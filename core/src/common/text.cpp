#include "hs/common/text.hpp"

#include <stdexcept>
#include <string>

namespace hs {

std::optional<double> parse_number(std::string_view text) {
  const std::string s(text);
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used != s.size()) return std::nullopt;
    return x;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace hs
