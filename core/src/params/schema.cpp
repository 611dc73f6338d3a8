#include "hs/params/registry.hpp"
#include "hs/params/schema.hpp"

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
  const auto wrong = [&] { return name + ": expected " + expected_form() + ", got '" + format_value(value) + "'"; };
  const auto out_of_range = [&] {
    return name + " out of range: expected " + expected_form() + ", got '" + format_value(value) + "'";
  };
  const auto in_range = [&](double x) { return std::isfinite(x) && x >= min && x <= max; };
  switch (type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(value)) return wrong();
      return std::nullopt;
    case ParamType::kInt:
      if (!std::holds_alternative<std::int64_t>(value)) return wrong();
      if (!in_range(static_cast<double>(std::get<std::int64_t>(value)))) return out_of_range();
      return std::nullopt;
    case ParamType::kDouble: {
      double x = 0;
      if (std::holds_alternative<double>(value)) x = std::get<double>(value);
      else if (std::holds_alternative<std::int64_t>(value)) x = static_cast<double>(std::get<std::int64_t>(value));
      else return wrong();
      if (!in_range(x)) return out_of_range();
      return std::nullopt;
    }
    case ParamType::kVec3:
      if (!std::holds_alternative<Vec3>(value)) return wrong();
      for (int i = 0; i < 3; ++i)
        if (!in_range(std::get<Vec3>(value)[i])) return out_of_range();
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

namespace detail {

ParamSpec make_spec(std::string name, ParamType type, const FieldInfo& info, ParamValue default_value) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.unit = info.unit;
  spec.min = info.min;
  spec.max = info.max;
  spec.live = info.live;
  spec.doc = info.doc;
  for (auto c : info.choices) spec.choices.emplace_back(c);
  spec.default_value = std::move(default_value);
  HS_ASSERT(!spec.check(spec.default_value), "default of " + spec.name + " fails its own range");
  return spec;
}

}  // namespace detail

void SpecTable::add(ParamSpec spec) {
  const bool fresh = index_.emplace(spec.name, specs_.size()).second;
  HS_ASSERT(fresh, "field registered twice: " + spec.name);
  specs_.push_back(std::move(spec));
}

const ParamSpec* SpecTable::find(std::string_view name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

std::optional<std::size_t> SpecTable::index_of(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

bool SpecTable::is_group(std::string_view prefix) const {
  const std::string p = std::string(prefix) + ".";
  const auto it = index_.lower_bound(p);
  return it != index_.end() && it->first.starts_with(p);
}

std::string SpecTable::unknown_message(std::string_view name, std::string_view what) const {
  std::string msg = "unknown " + std::string(what) + " '" + std::string(name) + "'";
  const auto near = suggest(name);
  if (!near.empty()) msg += " (did you mean " + near.front() + "?)";
  return msg;
}

std::vector<std::string> SpecTable::suggest(std::string_view name) const {
  // a name close as a whole, or one whose last component is close within the same group
  const auto dot = name.rfind('.');
  const std::string_view group = dot == std::string_view::npos ? std::string_view() : name.substr(0, dot);
  const std::string_view last = dot == std::string_view::npos ? name : name.substr(dot + 1);
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& s : specs_) {
    const auto sdot = s.name.rfind('.');
    const std::string_view sgroup =
        sdot == std::string::npos ? std::string_view() : std::string_view(s.name).substr(0, sdot);
    const std::string_view slast = sdot == std::string::npos ? std::string_view(s.name) : std::string_view(s.name).substr(sdot + 1);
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

template class BasicRegistry<Params>;

}  // namespace hs
