// A simulator scenario: one handover situation (the ten evaluation tasks of HANDOVER.md §11 live in
// config/scenarios/). Loaded from YAML with the same checks as parameter files.
#pragma once

#include "hs/common/types.hpp"
#include "hs/params/behavior.hpp"
#include "hs/params/schema.hpp"

#include <filesystem>
#include <string>

namespace hs {

enum class PersonaChoice { kNaive, kSemi, kExpert, kMix };
inline constexpr std::string_view kPersonaChoiceNames[] = {"naive", "semi", "expert", "mix"};
enum class Persona { kNaive, kSemi, kExpert };
inline constexpr std::string_view kPersonaNames[] = {"naive", "semi", "expert"};

enum class Handedness { kRight, kLeft, kMix };
inline constexpr std::string_view kHandednessNames[] = {"right", "left", "mix"};

/// How the simulated person behaves at the transfer.
enum class TransferStyle {
  kRandom,   ///< the person's own choice (hold, gentle pull, push), by persona
  kHold,     ///< hold it out / take it without any force ("visual" tasks)
  kPush,     ///< push the object into the robot's hand
  kPull,     ///< pull the object out of the robot's hand
  kEarly,    ///< as early as possible, while the arm still moves
  kRegrasp,  ///< pull it away as the hand closes, then offer it elsewhere
};
inline constexpr std::string_view kTransferStyleNames[] = {"random", "hold", "push", "pull", "early", "regrasp"};

/// Hard cases for perception.
enum class Posture {
  kNormal,
  kHandNearBody,  ///< the OTP is close to the person's own body
  kFoldedArms,    ///< arms folded until the reach starts
};
inline constexpr std::string_view kPostureNames[] = {"normal", "hand_near_body", "folded_arms"};

/// The behaviour's initiative for a scenario (the operator sets the HType of a trial; in the
/// simulator the scenario says it).
inline BehaviorInitiative behavior_initiative(Initiative i) {
  return i == Initiative::kRobot ? BehaviorInitiative::kRobot : BehaviorInitiative::kHuman;
}

struct Scenario {
  int task = 0;                    // evaluation task number (1..10; 0 = free scenario)
  std::string name = "free";       // short name
  std::string description;         // the instruction given to the participant
  Giver giver = Giver::kHuman;     // who holds the object at the start
  Initiative initiative = Initiative::kHuman;
  PersonaChoice persona = PersonaChoice::kMix;
  Handedness handedness = Handedness::kRight;
  double left_share = 0.1;         // [1] with "mix": share of left-handed persons
  TransferStyle transfer = TransferStyle::kRandom;
  Posture posture = Posture::kNormal;
  double start_distance = 2.5;     // [m] from the robot's torso when the scenario starts
  double start_lateral = 0.0;      // [m] sideways offset of the start
  double duration = 30.0;          // [s] scenario length
  int seed = 1;                    // default seed (the command line may override it)
  double camera_noise_scale = 1.0;  // [1] multiplies the camera's depth noise

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.task, {.name = "task", .min = 0, .max = 10, .doc = "evaluation task number (0 = free)"});
    v(s.name, {.name = "name", .doc = "short name"});
    v(s.description, {.name = "description", .doc = "the instruction given to the participant"});
    v(s.giver, {.name = "giver", .doc = "who holds the object at the start", .choices = kGiverNames});
    v(s.initiative, {.name = "initiative", .doc = "who starts the handover", .choices = kInitiativeNames});
    v(s.persona, {.name = "persona", .doc = "experience of the person", .choices = kPersonaChoiceNames});
    v(s.handedness, {.name = "handedness", .doc = "hand the person uses", .choices = kHandednessNames});
    v(s.left_share, {.name = "left_share", .unit = "1", .min = 0, .max = 1, .doc = "share of left-handers in a mix"});
    v(s.transfer, {.name = "transfer", .doc = "behaviour at the transfer", .choices = kTransferStyleNames});
    v(s.posture, {.name = "posture", .doc = "posture (hard perception cases)", .choices = kPostureNames});
    v(s.start_distance, {.name = "start_distance", .unit = "m", .min = 1.0, .max = 8.0, .doc = "start distance from the robot"});
    v(s.start_lateral, {.name = "start_lateral", .unit = "m", .min = -3.0, .max = 3.0, .doc = "sideways offset of the start"});
    v(s.duration, {.name = "duration", .unit = "s", .min = 1.0, .max = 3600.0, .doc = "scenario length"});
    v(s.seed, {.name = "seed", .min = 0, .max = 2147483647, .doc = "default random seed"});
    v(s.camera_noise_scale, {.name = "camera_noise_scale", .unit = "1", .min = 0, .max = 10,
                             .doc = "multiplies the depth camera noise"});
  }
};

using ScenarioSchema = BasicRegistry<Scenario>;

/// Loads a scenario file; throws InputError with file, line and the expected form.
Scenario load_scenario(const std::filesystem::path& file);
/// The scenario files of the ten evaluation tasks under `scenario_dir`, in task order.
std::vector<std::filesystem::path> task_scenarios(const std::filesystem::path& scenario_dir);

}  // namespace hs
