#include "hs/params/yaml.hpp"

#include "hs/common/text.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace hs {

namespace {

SourcePlace place_of(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return {source};
  return {source, mark.line + 1, mark.column + 1};
}

std::optional<double> as_number(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  const std::string& s = node.Scalar();
  if (s == ".inf" || s == "inf") return INFINITY;
  if (s == "-.inf" || s == "-inf") return -INFINITY;
  if (s == "nan" || s == ".nan") return std::nullopt;
  return parse_number(s);
}

std::optional<std::int64_t> as_integer(const YAML::Node& node) {
  if (!node.IsScalar()) return std::nullopt;
  const std::string& s = node.Scalar();
  try {
    std::size_t used = 0;
    const long long x = std::stoll(s, &used, 10);
    if (used != s.size()) return std::nullopt;
    return x;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Converts a YAML node to a value of the spec's type, or explains what was expected.
std::optional<ParamValue> convert(const ParamSpec& spec, const YAML::Node& node, std::string& error) {
  const auto fail = [&](const std::string& got) -> std::optional<ParamValue> {
    error = spec.name + ": expected " + spec.expected_form() + ", got " + got;
    return std::nullopt;
  };
  const auto describe = [](const YAML::Node& n) -> std::string {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  };
  switch (spec.type) {
    case ParamType::kBool: {
      bool b = false;
      if (node.IsScalar() && YAML::convert<bool>::decode(node, b)) return ParamValue{b};
      return fail(describe(node));
    }
    case ParamType::kInt:
      if (auto i = as_integer(node)) return ParamValue{*i};
      return fail(describe(node));
    case ParamType::kDouble:
      if (auto x = as_number(node)) return ParamValue{*x};
      return fail(describe(node));
    case ParamType::kVec3: {
      if (!node.IsSequence() || node.size() != 3) return fail(describe(node));
      Vec3 v;
      for (int i = 0; i < 3; ++i) {
        auto x = as_number(node[i]);
        if (!x) return fail("a list with " + describe(node[i]));
        v[i] = *x;
      }
      return ParamValue{v};
    }
    case ParamType::kString:
    case ParamType::kChoice:
      if (node.IsScalar()) return ParamValue{node.Scalar()};
      return fail(describe(node));
    case ParamType::kStringList: {
      if (!node.IsSequence()) return fail(describe(node));
      std::vector<std::string> list;
      for (const auto& item : node) {
        if (!item.IsScalar()) return fail("a list with " + describe(item));
        list.push_back(item.Scalar());
      }
      return ParamValue{list};
    }
  }
  return fail(describe(node));
}

void walk(const YAML::Node& map, const std::string& prefix, const std::string& source, const SpecTable& registry,
          std::string_view what, std::vector<Assignment>& values, std::vector<Diagnostic>& errors) {
  for (const auto& kv : map) {
    const YAML::Node& key = kv.first;
    const YAML::Node& value = kv.second;
    if (!key.IsScalar()) {
      errors.push_back({place_of(source, key.Mark()), "keys must be plain names"});
      continue;
    }
    const std::string name = prefix + key.Scalar();
    if (const ParamSpec* spec = registry.find(name)) {
      std::string error;
      if (auto v = convert(*spec, value, error)) {
        if (auto range = spec->check(*v)) errors.push_back({place_of(source, value.Mark()), *range});
        else values.push_back({name, std::move(*v), place_of(source, value.Mark())});
      } else {
        errors.push_back({place_of(source, value.Mark()), error});
      }
    } else if (registry.is_group(name)) {
      if (value.IsMap()) walk(value, name + ".", source, registry, what, values, errors);
      else if (!value.IsNull())
        errors.push_back({place_of(source, value.Mark()), "'" + name + "' is a group: expected a mapping of its parameters"});
    } else {
      errors.push_back({place_of(source, key.Mark()), registry.unknown_message(name, what)});
    }
  }
}

void emit_value(YAML::Emitter& out, const ParamValue& value) {
  struct {
    YAML::Emitter& out;
    void operator()(bool b) const { out << b; }
    void operator()(std::int64_t i) const { out << static_cast<long long>(i); }
    void operator()(double d) const { out << format_number(d); }  // shortest exact text
    void operator()(const Vec3& v) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < 3; ++i) out << format_number(v[i]);
      out << YAML::EndSeq;
    }
    void operator()(const std::string& s) const { out << YAML::DoubleQuoted << s; }
    void operator()(const std::vector<std::string>& l) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (const auto& s : l) out << YAML::DoubleQuoted << s;
      out << YAML::EndSeq;
    }
  } emit{out};
  std::visit(emit, value);
}

std::string comment_of(const ParamSpec& spec) {
  std::string c = spec.doc;
  if (!spec.unit.empty() && spec.unit != "1") c += " [" + spec.unit + "]";
  if (std::isfinite(spec.min) || std::isfinite(spec.max))
    c += " range " + format_number(spec.min) + ".." + format_number(spec.max);
  if (spec.type == ParamType::kChoice) c += " (" + spec.expected_form() + ")";
  if (spec.live) c += " (live)";
  return c;
}

}  // namespace

std::vector<Assignment> parse_yaml(std::string_view text, const std::string& source, const SpecTable& schema,
                                   std::string_view what) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(place_of(source, e.mark), "broken YAML: " + e.msg);
  }
  if (root.IsNull()) return {};  // an empty file changes nothing
  if (!root.IsMap()) throw InputError(place_of(source, root.Mark()), "expected a mapping of names to values");
  std::vector<Assignment> values;
  std::vector<Diagnostic> errors;
  walk(root, "", source, schema, what, values, errors);
  if (!errors.empty()) throw InputError(std::move(errors));
  return values;
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string to_yaml(const SpecTable& schema, const std::function<std::optional<ParamValue>(std::size_t)>& get,
                    bool comments) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  std::vector<std::string> open;  // the group path currently open in the emitter
  for (std::size_t index = 0; index < schema.specs().size(); ++index) {
    const ParamSpec& spec = schema.specs()[index];
    const auto value = get(index);
    if (!value) continue;
    std::vector<std::string> parts;
    std::stringstream ss(spec.name);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    const std::vector<std::string> groups(parts.begin(), parts.end() - 1);
    std::size_t common = 0;
    while (common < open.size() && common < groups.size() && open[common] == groups[common]) ++common;
    while (open.size() > common) {
      out << YAML::EndMap;
      open.pop_back();
    }
    for (std::size_t i = common; i < groups.size(); ++i) {
      out << YAML::Key << groups[i] << YAML::Value << YAML::BeginMap;
      open.push_back(groups[i]);
    }
    out << YAML::Key << parts.back() << YAML::Value;
    emit_value(out, *value);
    if (comments) out << YAML::Comment(comment_of(spec));
  }
  while (!open.empty()) {
    out << YAML::EndMap;
    open.pop_back();
  }
  out << YAML::EndMap;
  std::string text = out.c_str();
  if (text == "{}") text.clear();
  return text + "\n";
}

void save_params_file(const std::filesystem::path& file, const Params& params, const ParamRegistry& registry,
                      bool comments) {
  const auto tmp = std::filesystem::path(file.string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({file.string()}, "cannot write parameter file");
    out << "# handover-studio parameters (see `handover-studio params list` for every entry)\n";
    out << params_to_yaml(params, registry, comments);
    if (!out) throw InputError({file.string()}, "write failed");
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace hs
