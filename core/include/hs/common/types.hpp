// Vocabulary shared by every module: time, sides, handover types.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace hs {

/// Time in seconds since the start of a session (simulated or wall clock, see Source).
using Seconds = double;

/// Times on a nanosecond grid, the resolution of ROS time. A clock that counts whole nanoseconds
/// and converts with `seconds_from_ns` survives a trip through a recording bit for bit, because
/// `ns_from_seconds(seconds_from_ns(n)) == n` for any session shorter than a month.
inline Seconds seconds_from_ns(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline std::int64_t ns_from_seconds(Seconds t) { return std::llround(t * 1e9); }

enum class Side { kRight, kLeft };
inline constexpr std::string_view kSideNames[] = {"right", "left"};
inline std::string_view to_string(Side s) { return kSideNames[static_cast<int>(s)]; }
inline Side other(Side s) { return s == Side::kRight ? Side::kLeft : Side::kRight; }

/// Who gives the object in a handover.
enum class Giver { kHuman, kRobot };
inline constexpr std::string_view kGiverNames[] = {"human", "robot"};

/// Who takes the initiative (HANDOVER.md §2, Table 3.1).
enum class Initiative { kHuman, kRobot };
inline constexpr std::string_view kInitiativeNames[] = {"human", "robot"};

/// HType 1..4 from initiative and giver.
constexpr int handover_type(Initiative initiative, Giver giver) {
  if (initiative == Initiative::kHuman) return giver == Giver::kHuman ? 1 : 3;
  return giver == Giver::kHuman ? 2 : 4;
}

}  // namespace hs
