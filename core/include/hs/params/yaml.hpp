// YAML files of schema'd structs (parameters, scenarios). A file mirrors the dotted names as nested
// mappings ("transfer: {force: {threshold: 0.3}}") and may hold any subset: what it leaves out keeps
// its current value. Loading checks every entry against the schema — unknown keys, wrong types,
// values out of range and broken YAML all fail with file, line, column and the expected form; all
// problems of a file are reported at once and nothing is applied from a file that has any.
#pragma once

#include "hs/params/registry.hpp"
#include "hs/params/schema.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace hs {

/// One checked "name = value" from a file.
struct Assignment {
  std::string name;
  ParamValue value;
  SourcePlace where;
};

/// Parses and checks YAML `text` against `schema`; throws InputError with one diagnostic per
/// problem. `what` names the kind of entry in messages ("parameter", "scenario field").
std::vector<Assignment> parse_yaml(std::string_view text, const std::string& source, const SpecTable& schema,
                                   std::string_view what = "parameter");
/// The whole content of a file; throws InputError when it cannot be read.
std::string read_text_file(const std::filesystem::path& file);

enum class YamlContent { kAll, kChangedOnly };

/// Nested YAML of the values `get(index)` returns for each spec (nothing: left out); `comments`
/// adds meaning, unit, range and live after each value.
std::string to_yaml(const SpecTable& schema, const std::function<std::optional<ParamValue>(std::size_t)>& get,
                    bool comments);

/// Applies YAML `text` on top of `root` (all or nothing).
template <class Root>
void apply_yaml(std::string_view text, const std::string& source, const BasicRegistry<Root>& schema, Root& root,
                std::string_view what = "parameter") {
  const auto assignments = parse_yaml(text, source, schema, what);
  Root staged = root;
  for (const auto& a : assignments) schema.set(staged, a.name, a.value, a.where);
  root = std::move(staged);
}

template <class Root>
Root load_yaml_file(const std::filesystem::path& file, const BasicRegistry<Root>& schema, const Root& base = {},
                    std::string_view what = "parameter") {
  Root out = base;
  apply_yaml(read_text_file(file), file.string(), schema, out, what);
  return out;
}

template <class Root>
std::string to_yaml(const Root& root, const BasicRegistry<Root>& schema, bool comments = true,
                    YamlContent content = YamlContent::kAll) {
  const Root defaults{};
  return to_yaml(
      schema,
      [&](std::size_t i) -> std::optional<ParamValue> {
        ParamValue v = schema.get(root, i);
        if (content == YamlContent::kChangedOnly && v == schema.get(defaults, i)) return std::nullopt;
        return v;
      },
      comments);
}

// The parameter files of handover-studio.
inline void apply_params_yaml(std::string_view text, const std::string& source, const ParamRegistry& registry,
                              Params& params) {
  apply_yaml(text, source, registry, params);
}
inline Params load_params_file(const std::filesystem::path& file, const ParamRegistry& registry,
                               const Params& base = {}) {
  return load_yaml_file(file, registry, base);
}
inline std::string params_to_yaml(const Params& params, const ParamRegistry& registry, bool comments = true,
                                  YamlContent content = YamlContent::kAll) {
  return to_yaml(params, registry, comments, content);
}
/// Writes params_to_yaml to `file` (through a temporary file, so a failed write loses nothing).
void save_params_file(const std::filesystem::path& file, const Params& params, const ParamRegistry& registry,
                      bool comments = true);

}  // namespace hs
