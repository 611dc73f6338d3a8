// YAML files of parameters. A file mirrors the dotted names as nested mappings
// ("transfer: {force: {threshold: 0.3}}") and may hold any subset: what it leaves out keeps its
// current value. Loading checks every entry against the registry — unknown keys, wrong types,
// values out of range and broken YAML all fail with file, line, column and the expected form; all
// problems of a file are reported at once and nothing is applied from a file that has any.
#pragma once

#include "hs/params/registry.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace hs {

/// Applies the parameters in YAML `text` on top of `params` (all or nothing). `source` names the
/// text in errors. Throws InputError with one diagnostic per problem.
void apply_params_yaml(std::string_view text, const std::string& source, const ParamRegistry& registry,
                       Params& params);

/// Reads a file and applies it on top of `base`.
Params load_params_file(const std::filesystem::path& file, const ParamRegistry& registry,
                        const Params& base = {});

enum class YamlContent { kAll, kChangedOnly };

/// Nested YAML of `params`; with comments (unit, range, live, meaning) when `comments` is true.
std::string params_to_yaml(const Params& params, const ParamRegistry& registry, bool comments = true,
                           YamlContent content = YamlContent::kAll);

/// Writes params_to_yaml to `file` (through a temporary file, so a failed write loses nothing).
void save_params_file(const std::filesystem::path& file, const Params& params, const ParamRegistry& registry,
                      bool comments = true);

}  // namespace hs
