#include "commands.hpp"

#include "hs/params/yaml.hpp"

#include <cstdio>
#include <iostream>

namespace hs::app {

namespace {
std::string range_of(const ParamSpec& s) {
  switch (s.type) {
    case ParamType::kInt:
    case ParamType::kDouble:
    case ParamType::kVec3: return "[" + format_number(s.min) + ", " + format_number(s.max) + "]";
    case ParamType::kChoice: {
      std::string out;
      for (const auto& c : s.choices) out += (out.empty() ? "" : "|") + c;
      return out;
    }
    default: return "";
  }
}
}  // namespace

int params_list(const Context& ctx, bool markdown) {
  if (markdown) {
    std::cout << "| name | type | unit | range | live | default | meaning |\n|---|---|---|---|---|---|---|\n";
    for (const auto& s : ctx.registry.specs()) {
      std::cout << "| `" << s.name << "` | " << to_string(s.type) << " | " << s.unit << " | " << range_of(s) << " | "
                << (s.live ? "yes" : "no") << " | `" << format_value(s.default_value) << "` | " << s.doc << " |\n";
    }
    return kOk;
  }
  std::printf("%-44s %-8s %-5s %-22s %-4s %-28s %s\n", "NAME", "TYPE", "UNIT", "RANGE", "LIVE", "DEFAULT", "MEANING");
  for (const auto& s : ctx.registry.specs()) {
    std::printf("%-44s %-8s %-5s %-22s %-4s %-28s %s\n", s.name.c_str(), std::string(to_string(s.type)).c_str(),
                s.unit.c_str(), range_of(s).c_str(), s.live ? "yes" : "no", format_value(s.default_value).c_str(),
                s.doc.c_str());
  }
  std::printf("%zu parameters\n", ctx.registry.specs().size());
  return kOk;
}

int params_show(const Context& ctx, bool yaml, bool changed_only) {
  if (yaml) {
    std::cout << params_to_yaml(ctx.params, ctx.registry, true,
                                changed_only ? YamlContent::kChangedOnly : YamlContent::kAll);
    return kOk;
  }
  const Params defaults;
  for (const auto& s : ctx.registry.specs()) {
    const ParamValue v = ctx.registry.get(ctx.params, s.name);
    const bool changed = v != ctx.registry.get(defaults, s.name);
    if (changed_only && !changed) continue;
    std::printf("%s%-44s = %s%s%s\n", changed ? "*" : " ", s.name.c_str(), format_value(v).c_str(),
                s.unit.empty() || s.unit == "1" ? "" : (" " + s.unit).c_str(),
                changed ? ("   (default " + format_value(s.default_value) + ")").c_str() : "");
  }
  return kOk;
}

int params_check(const Context& ctx, const std::filesystem::path& file) {
  try {
    const Params p = load_params_file(file, ctx.registry);
    const auto changed = ctx.registry.diff(Params{}, p);
    std::printf("%s: ok (%zu of %zu parameters differ from the defaults)\n", file.string().c_str(), changed.size(),
                ctx.registry.specs().size());
    for (const auto& name : changed)
      std::printf("  %s = %s\n", name.c_str(), format_value(ctx.registry.get(p, name)).c_str());
    return kOk;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::fprintf(stderr, "%s: %zu problem%s\n", file.string().c_str(), e.diagnostics().size(),
                 e.diagnostics().size() == 1 ? "" : "s");
    return kBadInput;
  }
}

int params_save(const Context& ctx, const std::filesystem::path& file) {
  save_params_file(file, ctx.params, ctx.registry);
  std::printf("wrote %zu parameters to %s\n", ctx.registry.specs().size(), file.string().c_str());
  return kOk;
}

}  // namespace hs::app
