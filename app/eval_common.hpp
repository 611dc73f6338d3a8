// What the evaluation commands share: the trial matrix (tasks x personas x seeds), the output
// folder, summary.json, and number formatting for tables.
#pragma once

#include "commands.hpp"

#include "hs/common/commands.hpp"
#include "hs/sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hs::app {

struct EvalArgs {
  std::string tasks = "all";    ///< "all", "3", "1,4,6", "2-5"
  std::string persona = "all";  ///< naive | semi | expert | mix | all (each of the three)
  int trials = 1;               ///< seeds per task and persona
  std::uint64_t seed = 1;       ///< first seed
  std::filesystem::path out = "out";
};

struct Trial {
  Scenario scenario;
  std::uint64_t seed = 0;
  std::string condition = "normal";  ///< variant of the scenario (hard cases)
};

/// The task scenarios selected by `spec`; throws InputError naming --tasks.
std::vector<Scenario> select_tasks(const Context& ctx, const std::string& spec);
/// The personas selected by `spec`; throws InputError naming --persona.
std::vector<PersonaChoice> select_personas(const std::string& spec);
/// tasks x personas x trials, seeds counted up from args.seed.
std::vector<Trial> trial_matrix(const Context& ctx, const EvalArgs& args);

/// The scripted robot of the evaluations that run before the behaviour exists: when the person
/// starts to reach, Floka holds its right arm out in front of it (3 s), so that its hand, fingers
/// and carried object come into the camera's view near the person's hand.
JointTrajectory present_arm();

/// Creates the output folder; throws InputError when it cannot.
void prepare_out(const std::filesystem::path& out);
void write_json(const std::filesystem::path& file, const nlohmann::json& j);

/// Runs jobs 0..count-1 on `threads` worker threads (0: every core) with a progress bar labelled
/// `label`. `make_worker` is called once per thread and returns that thread's job function (so a
/// worker can own what is not thread-safe, e.g. a collision checker). The first exception a job
/// throws is rethrown once every worker stopped (the other jobs still run).
void run_parallel(std::size_t count, int threads, const std::string& label,
                  const std::function<std::function<void(std::size_t)>()>& make_worker);

double median(std::vector<double> v);
double percentile(std::vector<double> v, double p);  ///< p in [0, 100]
double mean(const std::vector<double>& v);

}  // namespace hs::app
