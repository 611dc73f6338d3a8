// The field vocabulary of parameter structs (STYLE.md habit 2). Every module's parameter struct
// lists its fields once, in a static `fields(self, visitor)` function:
//
//   struct ForceParams {
//     double threshold = 0.25;  // [1] transfer signal threshold while the arm moves
//     template <class S, class V> static void fields(S& s, V& v) {
//       v(s.threshold, {.name = "threshold", .unit = "1", .min = 0, .max = 10, .live = true,
//                       .doc = "transfer signal threshold while the arm moves"});
//     }
//   };
//
// and groups nest with `v.group("name", s.member)`. The registry, YAML load/save/validate, the
// tuning panel and the MQTT parameter topics are all generated from these lists.
#pragma once

#include "hs/common/math.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace hs {

enum class ParamType { kBool, kInt, kDouble, kVec3, kString, kChoice, kStringList };

std::string_view to_string(ParamType type);

/// A parameter value of any type; choices are held by name.
using ParamValue = std::variant<bool, std::int64_t, double, Vec3, std::string, std::vector<std::string>>;

/// What a struct says about one of its fields.
struct FieldInfo {
  std::string_view name;  ///< last component of the dotted name
  std::string_view unit;  ///< SI unit ("m", "s", "rad", "N", "Hz", "1" dimensionless, "" none)
  double min = -std::numeric_limits<double>::infinity();  ///< inclusive; numbers and Vec3 parts
  double max = std::numeric_limits<double>::infinity();   ///< inclusive
  bool live = false;        ///< may change while a session runs (applied between ticks)
  std::string_view doc;     ///< one-line meaning
  std::span<const std::string_view> choices = {};  ///< names of an enum field, in value order
};

template <class T>
concept ParamEnum = std::is_enum_v<T>;

}  // namespace hs
