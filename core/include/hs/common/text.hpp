// Small text helpers shared by the parsers of files and options.
#pragma once

#include <optional>
#include <string_view>

namespace hs {

/// The number that is the whole of `text` (decimal or exponent form, as std::stod reads it), or
/// nothing when text is not exactly one number.
std::optional<double> parse_number(std::string_view text);

}  // namespace hs
