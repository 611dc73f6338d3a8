#include "session.hpp"

#include "hs/common/error.hpp"
#include "hs/params/yaml.hpp"

namespace hs::app {

namespace {

const ParamRegistry& registry() {
  static const ParamRegistry r;
  return r;
}

/// The operator sets the HType of a trial; in the simulator the scenario says who has the initiative.
Params with_scenario(Params params, const Scenario& scenario) {
  params.behavior.initiative = behavior_initiative(scenario.initiative);
  return params;
}

}  // namespace

namespace {
// One recorded revision's parameters with the overrides laid over them.
Params revision_params(const Recording& recording, const ParamRevision& r, const ParamRegistry& reg,
                       const std::string& overrides, const std::string& overrides_name) {
  Params p;
  apply_params_yaml(r.yaml, recording.file().string() + " (parameters of revision " + std::to_string(r.revision) + ")", reg, p);
  if (!overrides.empty()) apply_params_yaml(overrides, overrides_name, reg, p);
  return p;
}
}  // namespace

Params recorded_params(const Recording& recording, const ParamRegistry& reg, const Params& fallback,
                       const std::string& overrides, const std::string& overrides_name) {
  if (!recording.params().empty())
    return revision_params(recording, recording.params().front(), reg, overrides, overrides_name);
  Params p = fallback;
  if (!overrides.empty()) apply_params_yaml(overrides, overrides_name, reg, p);
  return p;
}

Session::Session(const RobotModel& model, const Params& params, SessionSource source,
                 const std::filesystem::path& bt_directory)
    : model_(model), params_(params), spec_(std::move(source)) {
  if (auto* sim = std::get_if<SimulatedSource>(&spec_)) {
    auto world = std::make_shared<SimWorld>(model, params, sim->scenario, sim->seed);
    world_ = world.get();
    source_ = std::move(world);
  } else if (auto* rec = std::get_if<RecordedSource>(&spec_)) {
    params_ = recorded_params(*rec->recording, registry(), params, rec->overrides, rec->overrides_name);
    auto replay = std::make_shared<ReplaySource>(rec->recording, 0.0);
    replay_ = replay.get();
    source_ = std::move(replay);
    next_recorded_revision_ = rec->recording->params().empty() ? 0 : 1;
  } else {
    source_ = std::get<ExternalSource>(spec_).source;
  }
  stack_ = std::make_unique<HandoverStack>(model, stack_params(params_), bt_directory);
}

Session::~Session() = default;

const SimWorld& Session::world() const {
  HS_ASSERT(world_ != nullptr, "the session does not run the simulator");
  return *world_;
}

Params Session::stack_params(const Params& params) const {
  return world_ ? with_scenario(params, world_->scenario()) : params;
}

void Session::apply_recorded_revisions() {
  const auto* rec = std::get_if<RecordedSource>(&spec_);
  if (!rec) return;
  const auto& revisions = rec->recording->params();
  // a revision recorded at t took effect before the tick that began at t
  while (next_recorded_revision_ < revisions.size() && revisions[next_recorded_revision_].t <= now() + 1e-9) {
    const ParamRevision& r = revisions[next_recorded_revision_++];
    const Params p = revision_params(*rec->recording, r, registry(), rec->overrides, rec->overrides_name);
    params_ = p;
    revision_ = r.revision;
    stack_->set_params(p);
  }
}

const SensorBatch& Session::tick() {
  apply_recorded_revisions();
  batch_ = source_->advance(source_->now() + tick_period());
  const Seconds t = source_->now();
  for (FaceDetection& f : pending_faces_) {
    f.stamp = f.arrival = t;
    batch_.faces.push_back(f);
  }
  pending_faces_.clear();
  // the object the robot carries (the Source's grasp state)
  std::optional<Iso3> carried;
  OperatorInput op = pending_;
  if (world_) {
    const auto holder = world_->object().holder;
    if (holder == ObjectHolder::kRobot || holder == ObjectHolder::kBoth) carried = world_->object().pose;
  } else if (replay_) {
    carried = replay_->carried();
    op.start |= replay_->operator_input().start;
    op.emergency_stop |= replay_->operator_input().emergency_stop;
    op.release |= replay_->operator_input().release;
  }
  const Commands commands = stack_->step(t, batch_, carried, op);
  pending_ = {};
  if (!commands.empty()) source_->send(commands);
  if (writer_) {
    writer_->write_tick({t, batch_, carried, op, commands});
    writer_->write_outputs(stack_->scene(t, source_->name()));
    if (world_) {
      Scene truth;
      add_simulator_truth(*world_, truth);
      std::vector<std::pair<Seconds, std::string>> events;
      for (; sim_events_written_ < world_->events().size(); ++sim_events_written_)
        events.emplace_back(world_->events()[sim_events_written_].t, world_->events()[sim_events_written_].what);
      writer_->write_sim_truth(t, truth.object, events);
    }
  }
  return batch_;
}

void Session::add_face(const FaceDetection& face) { pending_faces_.push_back(face); }

void Session::press(const OperatorInput& op) {
  pending_.start |= op.start;
  pending_.emergency_stop |= op.emergency_stop;
  pending_.release |= op.release;
}

Scene Session::scene() const {
  const Seconds t = source_->now();
  Scene s = stack_->scene(t, source_->name());
  s.param_revision = revision_;
  if (world_) {
    // the OTP error against where the simulated person means to end the reach
    const HumanTruth& truth = world_->human().truth();
    if (s.otp.integrated_otp && truth.reach_start >= 0)
      s.signals.push_back({"OTP error (integrated vs the person's planned end) [m]", (*s.otp.integrated_otp - truth.planned_otp).norm(), 0.05});
    add_simulator_truth(*world_, s);
    for (const auto& e : world_->events()) s.phase_history.push_back({e.t, "", e.what, "simulator"});
  } else if (replay_) {
    // a simulated recording keeps the simulator's object and what its person did
    if (auto object = replay_->sim_object()) {
      object->radius = params_.object.radius;
      object->length = params_.object.length;
      s.object = *object;
    }
    for (const auto& [at, what] : replay_->recording().sim_events())
      if (at <= t + 1e-9) s.phase_history.push_back({at, "", what, "simulator"});
  }
  if (writer_) s.labels.push_back({Vec3(0, 0, 2.1), "REC " + writer_->file().filename().string(), {1.0f, 0.25f, 0.2f, 1.0f}});
  return s;
}

void Session::set_params(const Params& params, int revision) {
  params_ = params;
  revision_ = revision;
  if (world_) world_->update_live_params(params);
  stack_->set_params(stack_params(params));
  if (writer_) writer_->write_params(now(), revision, params_to_yaml(stack_params(params), registry(), false));
}

void Session::start_recording(const std::filesystem::path& file, BagCompression compression) {
  stop_recording();
  RecordingHeader header;
  header.source = source_->name();
  if (const auto* sim = std::get_if<SimulatedSource>(&spec_)) {
    header.scenario = sim->scenario.name;
    header.seed = sim->seed;
  }
  header.joint_names = model_.variable_names();
  header.tick_period = tick_period();
  if (replay_ && replay_->recording().written_by_studio())
    header.origin_ns = replay_->recording().header().origin_ns;  // a re-recording keeps the original's clock
  writer_ = std::make_unique<RecordingWriter>(file, params_.ros.topics, params_.model.frames, header, compression);
  writer_->write_params(now(), revision_, params_to_yaml(stack_params(params_), registry(), false));
  if (world_) sim_events_written_ = 0;
}

std::optional<RecordingStats> Session::stop_recording() {
  if (!writer_) return std::nullopt;
  writer_->close();
  RecordingStats stats = writer_->stats();
  writer_.reset();
  return stats;
}

}  // namespace hs::app
