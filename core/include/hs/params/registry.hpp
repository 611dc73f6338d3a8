// The parameter registry: every parameter described once (dotted name, type, unit, range, meaning,
// live-tunable, default), built by visiting the field lists of `Params`. Reads and writes
// parameters of any `Params` value by name, with type and range checks.
#pragma once

#include "hs/common/error.hpp"
#include "hs/params/field.hpp"
#include "hs/params/params.hpp"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

struct ParamSpec {
  std::string name;  ///< dotted, e.g. "transfer.force.threshold"
  ParamType type = ParamType::kDouble;
  std::string unit;
  double min = 0.0;
  double max = 0.0;
  bool live = false;
  std::string doc;
  std::vector<std::string> choices;  ///< for kChoice
  ParamValue default_value;

  /// The form a value must have, e.g. "a number in [0, 10] (m)" or "one of: keep_bt, face_away".
  std::string expected_form() const;
  /// An error message when `value` has the wrong type or is out of range, else nothing.
  std::optional<std::string> check(const ParamValue& value) const;
};

/// Formats a value the way YAML and the CLI show it (numbers with full precision).
std::string format_value(const ParamValue& value);
/// A number as format_value shows it ("inf" / "-inf" for unbounded range ends).
std::string format_number(double x);

class ParamRegistry {
 public:
  ParamRegistry();

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(std::string_view name) const;
  /// True when `prefix` names a group (some parameter is called "prefix.<something>").
  bool is_group(std::string_view prefix) const;
  /// Up to three registered names close to `name` (for "did you mean ...").
  std::vector<std::string> suggest(std::string_view name) const;

  ParamValue get(const Params& params, std::string_view name) const;
  /// Sets one parameter after checking type and range; throws InputError naming `where`.
  void set(Params& params, std::string_view name, const ParamValue& value,
           const SourcePlace& where = {}) const;
  /// Range / choice problems of a whole parameter set, one diagnostic per bad value.
  std::vector<Diagnostic> validate(const Params& params, const std::string& source = {}) const;
  /// Names whose values differ between `a` and `b`, in registry order.
  std::vector<std::string> diff(const Params& a, const Params& b) const;

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::size_t, std::less<>> index_;
};

}  // namespace hs
