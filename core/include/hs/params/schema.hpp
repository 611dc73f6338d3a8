// Schemas of plain structs described by `fields(self, visitor)` lists (see field.hpp): every field
// once, with dotted name, type, unit, range, meaning, live-tunable flag and default. The parameter
// registry (registry.hpp) is the schema of `Params`; scenario files use the same machinery, so
// every YAML file of the project is validated the same way (yaml.hpp).
#pragma once

#include "hs/common/error.hpp"
#include "hs/params/field.hpp"

#include <algorithm>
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

  /// The form a value must have, e.g. "a number in [0, 10] (m)" or "one of: keep_bt face_away".
  std::string expected_form() const;
  /// An error message when `value` has the wrong type or is out of range, else nothing.
  std::optional<std::string> check(const ParamValue& value) const;
};

/// Formats a value the way YAML and the CLI show it (numbers as the shortest exact text).
std::string format_value(const ParamValue& value);
/// A number as format_value shows it ("inf" / "-inf" for unbounded range ends).
std::string format_number(double x);

/// The specs of a schema and lookups by name (independent of the struct type).
class SpecTable {
 public:
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(std::string_view name) const;
  std::optional<std::size_t> index_of(std::string_view name) const;
  /// True when `prefix` names a group (some field is called "prefix.<something>").
  bool is_group(std::string_view prefix) const;
  /// Up to three names close to `name` (for "did you mean ...").
  std::vector<std::string> suggest(std::string_view name) const;
  /// "unknown parameter 'x' (did you mean y?)"
  std::string unknown_message(std::string_view name, std::string_view what = "parameter") const;

 protected:
  void add(ParamSpec spec);

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::size_t, std::less<>> index_;
};

namespace detail {

template <class T>
constexpr ParamType type_of() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_same_v<U, bool>) return ParamType::kBool;
  else if constexpr (std::is_enum_v<U>) return ParamType::kChoice;
  else if constexpr (std::is_integral_v<U>) return ParamType::kInt;
  else if constexpr (std::is_floating_point_v<U>) return ParamType::kDouble;
  else if constexpr (std::is_same_v<U, Vec3>) return ParamType::kVec3;
  else if constexpr (std::is_same_v<U, std::string>) return ParamType::kString;
  else if constexpr (std::is_same_v<U, std::vector<std::string>>) return ParamType::kStringList;
  else static_assert(sizeof(U) == 0, "unsupported field type");
}

template <class T>
ParamValue to_value(const T& field, const FieldInfo& info) {
  if constexpr (std::is_same_v<T, bool>) return field;
  else if constexpr (std::is_enum_v<T>) {
    const auto i = static_cast<std::size_t>(field);
    HS_ASSERT(i < info.choices.size(), "enum value without a name in its FieldInfo");
    return std::string(info.choices[i]);
  } else if constexpr (std::is_integral_v<T>) return static_cast<std::int64_t>(field);
  else if constexpr (std::is_floating_point_v<T>) return static_cast<double>(field);
  else return field;
}

// Assumes `value` passed ParamSpec::check.
template <class T>
void from_value(T& field, const ParamValue& value, const FieldInfo& info) {
  if constexpr (std::is_same_v<T, bool>) field = std::get<bool>(value);
  else if constexpr (std::is_enum_v<T>) {
    const auto& name = std::get<std::string>(value);
    const auto it = std::find(info.choices.begin(), info.choices.end(), name);
    field = static_cast<T>(it - info.choices.begin());
  } else if constexpr (std::is_integral_v<T>) field = static_cast<T>(std::get<std::int64_t>(value));
  else if constexpr (std::is_floating_point_v<T>) {
    field = std::holds_alternative<std::int64_t>(value) ? static_cast<T>(std::get<std::int64_t>(value))
                                                         : static_cast<T>(std::get<double>(value));
  } else field = std::get<T>(value);
}

ParamSpec make_spec(std::string name, ParamType type, const FieldInfo& info, ParamValue default_value);

template <class Add>
struct SpecCollector {
  Add& add;
  std::string prefix;

  template <class T>
  void operator()(const T& field, const FieldInfo& info) {
    add(make_spec(prefix + std::string(info.name), type_of<T>(), info, to_value(field, info)));
  }
  template <class G>
  void group(std::string_view name, const G& g) {
    const auto saved = prefix;
    prefix += std::string(name) + ".";
    G::fields(g, *this);
    prefix = saved;
  }
};

// Calls f(field, info) on the index-th field of a (const or mutable) root.
template <class F>
struct IndexVisitor {
  std::size_t target;
  F& f;
  std::size_t count = 0;

  template <class T>
  void operator()(T& field, const FieldInfo& info) {
    if (count++ == target) f(field, info);
  }
  template <class G>
  void group(std::string_view, G& g) {
    std::remove_cv_t<G>::fields(g, *this);
  }
};

}  // namespace detail

/// The schema of struct `Root`: reads and writes its fields by dotted name, with checks.
template <class Root>
class BasicRegistry : public SpecTable {
 public:
  BasicRegistry() {
    const Root defaults{};
    auto add_spec = [this](ParamSpec s) { add(std::move(s)); };
    detail::SpecCollector<decltype(add_spec)> collector{add_spec, {}};
    Root::fields(defaults, collector);
  }

  ParamValue get(const Root& root, std::string_view name) const {
    const auto i = index_of(name);
    if (!i) throw InputError({std::string(name)}, unknown_message(name));
    return get(root, *i);
  }
  ParamValue get(const Root& root, std::size_t index) const {
    ParamValue out;
    visit_index(root, index, [&](const auto& field, const FieldInfo& info) { out = detail::to_value(field, info); });
    return out;
  }

  /// Sets one field after checking type and range; throws InputError naming `where`.
  void set(Root& root, std::string_view name, const ParamValue& value, const SourcePlace& where = {}) const {
    SourcePlace place = where;
    if (place.source.empty()) place.source = std::string(name);
    const auto i = index_of(name);
    if (!i) throw InputError(place, unknown_message(name));
    const ParamSpec& spec = specs()[*i];
    if (auto err = spec.check(value)) throw InputError(place, *err);
    visit_index(root, *i, [&](auto& field, const FieldInfo& info) { detail::from_value(field, value, info); });
  }

  /// Range / choice problems of a whole value, one diagnostic per bad field.
  std::vector<Diagnostic> validate(const Root& root, const std::string& source = {}) const {
    std::vector<Diagnostic> out;
    for (std::size_t i = 0; i < specs().size(); ++i)
      if (auto err = specs()[i].check(get(root, i))) out.push_back({{source.empty() ? specs()[i].name : source}, *err});
    return out;
  }

  /// Names whose values differ between `a` and `b`, in schema order.
  std::vector<std::string> diff(const Root& a, const Root& b) const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < specs().size(); ++i)
      if (get(a, i) != get(b, i)) out.push_back(specs()[i].name);
    return out;
  }

 private:
  template <class R, class F>
  static void visit_index(R& root, std::size_t index, F&& f) {
    detail::IndexVisitor<F> v{index, f};
    Root::fields(root, v);
  }
};

}  // namespace hs
