#include "session.hpp"

namespace hs::app {

namespace {
/// The operator sets the HType of a trial; in the simulator the scenario says who has the initiative.
Params with_scenario(Params params, const Scenario& scenario) {
  params.behavior.initiative = behavior_initiative(scenario.initiative);
  return params;
}
}  // namespace

Session::Session(const RobotModel& model, const Params& params, const Scenario& scenario, std::uint64_t seed,
                 const std::filesystem::path& bt_directory)
    : model_(model),
      params_(params),
      world_(std::make_unique<SimWorld>(model, params, scenario, seed)),
      stack_(model, with_scenario(params, scenario), bt_directory) {}

const SensorBatch& Session::tick() {
  batch_ = world_->advance(world_->now() + tick_period());
  for (FaceDetection& f : pending_faces_) {
    f.stamp = f.arrival = world_->now();
    batch_.faces.push_back(f);
  }
  pending_faces_.clear();
  const SensorBatch& batch = batch_;
  // the object the robot carries (the Source's grasp state)
  std::optional<Iso3> carried;
  const auto holder = world_->object().holder;
  if (holder == ObjectHolder::kRobot || holder == ObjectHolder::kBoth) carried = world_->object().pose;
  const Commands commands = stack_.step(world_->now(), batch, carried, pending_);
  pending_ = {};
  if (!commands.empty()) world_->send(commands);
  return batch_;
}

void Session::add_face(const FaceDetection& face) { pending_faces_.push_back(face); }

void Session::press(const OperatorInput& op) {
  pending_.start |= op.start;
  pending_.emergency_stop |= op.emergency_stop;
  pending_.release |= op.release;
}

Scene Session::scene() const {
  Scene s = stack_.scene(world_->now(), world_->name());
  // the OTP error against where the simulated person means to end the reach
  const HumanTruth& truth = world_->human().truth();
  if (s.otp.integrated_otp && truth.reach_start >= 0)
    s.signals.push_back({"OTP error (integrated vs the person's planned end) [m]", (*s.otp.integrated_otp - truth.planned_otp).norm(), 0.05});
  s.param_revision = revision_;
  add_simulator_truth(*world_, s);
  for (const auto& e : world_->events()) s.phase_history.push_back({e.t, "", e.what, "simulator"});
  return s;
}

void Session::set_params(const Params& params, int revision) {
  params_ = params;
  revision_ = revision;
  world_->update_live_params(params);
  stack_.set_params(with_scenario(params, world_->scenario()));
}

}  // namespace hs::app
