// Vocabulary shared by every module: time, sides, handover types.
#pragma once

#include <string_view>

namespace hs {

/// Time in seconds since the start of a session (simulated or wall clock, see Source).
using Seconds = double;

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
