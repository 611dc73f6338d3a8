#include "hs/params/registry.hpp"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <sstream>

namespace hs {

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kVec3: return "vec3";
    case ParamType::kString: return "string";
    case ParamType::kChoice: return "choice";
    case ParamType::kStringList: return "string list";
  }
  return "?";
}

namespace {

// ---- field <-> ParamValue ---------------------------------------------------------------------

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
  else static_assert(sizeof(U) == 0, "unsupported parameter field type");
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
    field = std::holds_alternative<std::int64_t>(value)
                ? static_cast<T>(std::get<std::int64_t>(value))
                : static_cast<T>(std::get<double>(value));
  } else field = std::get<T>(value);
}

// ---- visitors ---------------------------------------------------------------------------------

struct SpecCollector {
  std::vector<ParamSpec>& out;
  std::string prefix;

  template <class T>
  void operator()(const T& field, const FieldInfo& info) {
    ParamSpec spec;
    spec.name = prefix + std::string(info.name);
    spec.type = type_of<T>();
    spec.unit = info.unit;
    spec.min = info.min;
    spec.max = info.max;
    spec.live = info.live;
    spec.doc = info.doc;
    for (auto c : info.choices) spec.choices.emplace_back(c);
    spec.default_value = to_value(field, info);
    HS_ASSERT(!spec.check(spec.default_value), "default of " + spec.name + " fails its own range");
    out.push_back(std::move(spec));
  }
  template <class G>
  void group(std::string_view name, const G& g) {
    const auto saved = prefix;
    prefix += std::string(name) + ".";
    G::fields(g, *this);
    prefix = saved;
  }
};

// Calls f(field, info) on the index-th field of a (const or mutable) Params.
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

template <class P, class F>
void visit_index(P& params, std::size_t index, F&& f) {
  IndexVisitor<F> v{index, f};
  Params::fields(params, v);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string format_number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (std::isnan(x)) return "nan";
  // shortest text that reads back as the same double
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(x);
}

std::string format_value(const ParamValue& value) {
  struct {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const Vec3& v) const {
      return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
    }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::vector<std::string>& l) const {
      std::string out = "[";
      for (std::size_t i = 0; i < l.size(); ++i) out += (i ? ", " : "") + l[i];
      return out + "]";
    }
  } fmt;
  return std::visit(fmt, value);
}

std::string ParamSpec::expected_form() const {
  const bool bounded = std::isfinite(min) || std::isfinite(max);
  const std::string range = bounded ? " in [" + format_number(min) + ", " + format_number(max) + "]" : "";
  const std::string u = unit.empty() || unit == "1" ? "" : " (" + unit + ")";
  switch (type) {
    case ParamType::kBool: return "true or false";
    case ParamType::kInt: return "an integer" + range + u;
    case ParamType::kDouble: return "a number" + range + u;
    case ParamType::kVec3: return "a list of three numbers [x, y, z]" + range + u;
    case ParamType::kString: return "a string";
    case ParamType::kStringList: return "a list of strings";
    case ParamType::kChoice: {
      std::string out = "one of:";
      for (const auto& c : choices) out += " " + c;
      return out;
    }
  }
  return "?";
}

std::optional<std::string> ParamSpec::check(const ParamValue& value) const {
  const auto wrong = [&] { return "expected " + expected_form() + ", got '" + format_value(value) + "'"; };
  const auto in_range = [&](double x) { return std::isfinite(x) && x >= min && x <= max; };
  switch (type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(value)) return wrong();
      return std::nullopt;
    case ParamType::kInt:
      if (!std::holds_alternative<std::int64_t>(value)) return wrong();
      if (!in_range(static_cast<double>(std::get<std::int64_t>(value)))) return name + " out of range: " + wrong();
      return std::nullopt;
    case ParamType::kDouble: {
      double x = 0;
      if (std::holds_alternative<double>(value)) x = std::get<double>(value);
      else if (std::holds_alternative<std::int64_t>(value)) x = static_cast<double>(std::get<std::int64_t>(value));
      else return wrong();
      if (!in_range(x)) return name + " out of range: " + wrong();
      return std::nullopt;
    }
    case ParamType::kVec3:
      if (!std::holds_alternative<Vec3>(value)) return wrong();
      for (int i = 0; i < 3; ++i)
        if (!in_range(std::get<Vec3>(value)[i])) return name + " out of range: " + wrong();
      return std::nullopt;
    case ParamType::kString:
      if (!std::holds_alternative<std::string>(value)) return wrong();
      return std::nullopt;
    case ParamType::kChoice:
      if (!std::holds_alternative<std::string>(value) ||
          std::find(choices.begin(), choices.end(), std::get<std::string>(value)) == choices.end())
        return wrong();
      return std::nullopt;
    case ParamType::kStringList:
      if (!std::holds_alternative<std::vector<std::string>>(value)) return wrong();
      return std::nullopt;
  }
  return wrong();
}

ParamRegistry::ParamRegistry() {
  const Params defaults;
  SpecCollector collector{specs_, {}};
  Params::fields(defaults, collector);
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const bool fresh = index_.emplace(specs_[i].name, i).second;
    HS_ASSERT(fresh, "parameter registered twice: " + specs_[i].name);
  }
}

const ParamSpec* ParamRegistry::find(std::string_view name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

bool ParamRegistry::is_group(std::string_view prefix) const {
  const std::string p = std::string(prefix) + ".";
  const auto it = index_.lower_bound(p);
  return it != index_.end() && it->first.starts_with(p);
}

std::vector<std::string> ParamRegistry::suggest(std::string_view name) const {
  // a name close as a whole, or one whose last component is close within the same group
  const auto dot = name.rfind('.');
  const std::string_view group = dot == std::string_view::npos ? std::string_view() : name.substr(0, dot);
  const std::string_view last = dot == std::string_view::npos ? name : name.substr(dot + 1);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& s : specs_) {
    const auto sdot = s.name.rfind('.');
    const std::string_view sgroup = std::string_view(s.name).substr(0, sdot);
    const std::string_view slast = std::string_view(s.name).substr(sdot + 1);
    const std::size_t whole = edit_distance(name, s.name);
    const std::size_t part = edit_distance(last, slast);
    if (whole <= std::max<std::size_t>(2, s.name.size() / 8)) {
      scored.emplace_back(whole, s.name);
    } else if ((group.empty() || group == sgroup) && slast.size() >= 4 && part <= 2) {
      scored.emplace_back(part + 1, s.name);
    }
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < 3; ++i) out.push_back(scored[i].second);
  return out;
}

ParamValue ParamRegistry::get(const Params& params, std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) throw InputError({std::string(name)}, "unknown parameter");
  ParamValue out;
  visit_index(params, it->second, [&](const auto& field, const FieldInfo& info) { out = to_value(field, info); });
  return out;
}

void ParamRegistry::set(Params& params, std::string_view name, const ParamValue& value,
                        const SourcePlace& where) const {
  const auto it = index_.find(name);
  SourcePlace place = where;
  if (place.source.empty()) place.source = std::string(name);
  if (it == index_.end()) {
    std::string msg = "unknown parameter '" + std::string(name) + "'";
    const auto near = suggest(name);
    if (!near.empty()) msg += " (did you mean " + near.front() + "?)";
    throw InputError(place, msg);
  }
  if (auto err = specs_[it->second].check(value)) throw InputError(place, specs_[it->second].name + ": " + *err);
  visit_index(params, it->second, [&](auto& field, const FieldInfo& info) { from_value(field, value, info); });
}

std::vector<Diagnostic> ParamRegistry::validate(const Params& params, const std::string& source) const {
  std::vector<Diagnostic> out;
  for (const auto& spec : specs_) {
    if (auto err = spec.check(get(params, spec.name))) out.push_back({{source.empty() ? spec.name : source}, *err});
  }
  return out;
}

std::vector<std::string> ParamRegistry::diff(const Params& a, const Params& b) const {
  std::vector<std::string> out;
  for (const auto& spec : specs_) {
    if (get(a, spec.name) != get(b, spec.name)) out.push_back(spec.name);
  }
  return out;
}

}  // namespace hs
