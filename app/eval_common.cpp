#include "eval_common.hpp"

#include "progress.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

namespace hs::app {

JointTrajectory present_arm() {
  JointTrajectory t;
  t.controller = "right_arm";
  for (int i = 0; i < 7; ++i) t.joints.push_back("right_arm_j" + std::to_string(i));
  TrajectoryPoint p;
  p.positions = VecX(7);
  p.positions << 0.9, 0.0, 0.0, 0.65, 1.5708, 0.0, 0.0;
  p.time_from_start = 3.0;
  t.points.push_back(p);
  return t;
}

std::vector<Scenario> select_tasks(const Context& ctx, const std::string& spec) {
  const auto files = task_scenarios(ctx.resolve("config/scenarios"));
  std::vector<Scenario> all;
  for (const auto& f : files) all.push_back(load_scenario(f));
  if (spec == "all") return all;
  std::vector<int> numbers;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      const auto dash = item.find('-');
      std::size_t used = 0;
      if (dash != std::string::npos && dash > 0) {
        const int a = std::stoi(item.substr(0, dash), &used), b = std::stoi(item.substr(dash + 1));
        for (int k = a; k <= b; ++k) numbers.push_back(k);
      } else {
        numbers.push_back(std::stoi(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      }
    } catch (const std::exception&) {
      throw InputError({"--tasks"}, "'" + item + "' is not a task number (expected all, 3, 1,4,6 or 2-5)");
    }
  }
  std::vector<Scenario> out;
  for (int n : numbers) {
    const auto it = std::find_if(all.begin(), all.end(), [n](const Scenario& s) { return s.task == n; });
    if (it == all.end()) throw InputError({"--tasks"}, "no task " + std::to_string(n) + " (tasks are 1 to 10)");
    out.push_back(*it);
  }
  return out;
}

std::vector<PersonaChoice> select_personas(const std::string& spec) {
  if (spec == "all") return {PersonaChoice::kNaive, PersonaChoice::kSemi, PersonaChoice::kExpert};
  for (int i = 0; i < 4; ++i)
    if (kPersonaChoiceNames[i] == spec) return {static_cast<PersonaChoice>(i)};
  throw InputError({"--persona"}, "expected naive, semi, expert, mix or all, got '" + spec + "'");
}

std::vector<Trial> trial_matrix(const Context& ctx, const EvalArgs& args) {
  if (args.trials < 1) throw InputError({"--trials"}, "expected at least 1");
  const auto tasks = select_tasks(ctx, args.tasks);
  const auto personas = select_personas(args.persona);
  std::vector<Trial> out;
  std::uint64_t seed = args.seed;
  for (const Scenario& t : tasks)
    for (PersonaChoice p : personas)
      for (int k = 0; k < args.trials; ++k) {
        Trial trial;
        trial.scenario = t;
        trial.scenario.persona = p;
        trial.seed = seed++;
        out.push_back(trial);
      }
  return out;
}

void prepare_out(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) throw InputError({"--out " + out.string()}, "cannot create the folder");
}

void write_json(const std::filesystem::path& file, const nlohmann::json& j) {
  std::ofstream f(file);
  if (!f) throw InputError({file.string()}, "cannot write");
  f << j.dump(2) << "\n";
}

void run_parallel(std::size_t count, int threads, const std::string& label,
                  const std::function<std::function<void(std::size_t)>()>& make_worker) {
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;  // the first job that threw: rethrown here once every worker stopped
  std::mutex failure_mutex;
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t)
    pool.emplace_back([&, job = make_worker()]() {
      for (std::size_t k; (k = next.fetch_add(1)) < count;) {
        try {
          job(k);
        } catch (...) {
          const std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
        done.fetch_add(1);
      }
    });
  Progress progress(label, static_cast<double>(count));
  while (done.load() < count) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    progress.update(static_cast<double>(done.load()));
  }
  for (auto& t : pool) t.join();
  progress.finish();
  if (failure) std::rethrow_exception(failure);
}

double median(std::vector<double> v) { return percentile(std::move(v), 50.0); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

double mean(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace hs::app
