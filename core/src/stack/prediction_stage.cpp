#include "hs/stack/prediction_stage.hpp"

namespace hs {

namespace {
constexpr std::size_t kDynamicHistory = 45;  // dynamic OTPs the scene shows (1.5 s at 30 Hz)
constexpr float kMinKeypointConfidence = 0.3f;
}  // namespace

PredictionStage::PredictionStage(const RobotModel& model, const Params& params)
    : PredictionStage(model, params, params.prediction.otp.method) {}

PredictionStage::PredictionStage(const RobotModel& model, const Params& params, OtpMethod method)
    : model_(model),
      params_(params),
      method_(method),
      predictor_(make_otp_predictor(method, params.prediction.otp)),
      walking_(params.prediction.otp.body_velocity_window, params.prediction.otp.body_min_speed) {}

void PredictionStage::set_params(const Params& params) {
  params_ = params;
  predictor_->set_params(params.prediction.otp);
  walking_.set(params.prediction.otp.body_velocity_window, params.prediction.otp.body_min_speed);
}

void PredictionStage::begin(Seconds now, const PerceptionStage& perception) {
  predictor_->reset();
  walking_.reset();
  started_ = now;
  fed_ = now - 1e-6;
  initiated_ = false;
  presented_ = false;
  still_since_.reset();
  latest_ = {};
  history_.clear();
  dynamic_history_.clear();
  // the receiver: the robot's torso on the floor, facing the person (the robot-human axis of eq 8.2;
  // the base's x axis while nobody is tracked)
  std::vector<Iso3> links;
  model_.link_poses(perception.scene_builder().joint_positions(), links);
  const auto torso = model_.link_index(params_.model.frames.torso_upper);
  Vec3 origin = torso ? Vec3(links[static_cast<std::size_t>(*torso)].translation()) : Vec3::Zero();
  origin.z() = 0.0;
  double yaw = 0.0;
  if (const auto person = perception.person()) yaw = std::atan2(person->y() - origin.y(), person->x() - origin.x());
  receiver_ = {origin, yaw};
  predictor_->set_receiver(receiver_);
}

void PredictionStage::consume(const SensorBatch& batch, const PerceptionStage& perception) {
  const auto started = perception.started_at();
  if (!started) {
    started_.reset();
    return;
  }
  if (!started_ || *started_ != *started) begin(*started, perception);
  const HandTracker& tracker = perception.tracker();
  const Side side = tracker.result().hand;

  // the giver's body from the keypoints (base frame), for the static OTP
  for (const auto& s : batch.skeletons) {
    const Iso3 camera = perception.scene_builder().camera_pose();
    const auto& wrist = s[side == Side::kRight ? Keypoint::kRightWrist : Keypoint::kLeftWrist];
    const auto& torso = s[Keypoint::kTorso];
    predictor_->set_body(s.stamp, wrist.confidence >= kMinKeypointConfidence ? std::optional<Vec3>(camera * wrist.position) : std::nullopt,
                         torso.confidence >= kMinKeypointConfidence ? std::optional<Vec3>(camera * torso.position) : std::nullopt);
  }
  if (!batch.people.empty()) {
    for (const auto& p : batch.people) walking_.add(p.stamp, Vec3(p.position.x(), p.position.y(), 0.0));
    predictor_->set_body_velocity(walking_.velocity());
    if (const auto floor = walking_.position()) predictor_->set_floor_position(batch.people.back().stamp, *floor);
  }

  for (const auto& [stamp, position] : tracker.track_history()) {
    if (stamp <= fed_) continue;
    fed_ = stamp;
    if (!initiated_) {
      predictor_->initiate(stamp);
      initiated_ = true;
    }
    latest_ = predictor_->update(stamp, position);
    // a hand held out and still: the person waits with it out (no reach left to see)
    const OtpParams& p = params_.prediction.otp;
    if (!still_since_ || (position - still_at_).norm() > p.presented_still) {
      still_since_ = stamp;
      still_at_ = position;
      still_sum_.setZero();
      still_person_sum_.setZero();
      still_n_ = 0;
    }
    const auto person = perception.person();
    // out in front, towards the robot: a hand carrying the object at the hip (18 cm forward but
    // as far to the side) is no offer; nor is one carried 0.2-0.25 m in front of a person a metre
    // off. Judged where the hand rests (the mean since it came to rest) against where the person
    // stood meanwhile, not where each is now: a hand resting just inside the extent that sets off
    // crosses it while it has not yet moved presented_still, and one person-track sample 6 cm
    // behind the person (its noise) would make a carried hand an offer for a frame or three. A
    // hand held still within presented_near of the robot's torso is an offer however far it is out
    // from the person: one standing close holds the object no further out than people carry it.
    bool out = false;
    if (person) {
      still_sum_ += position;
      still_person_sum_ += *person;
      ++still_n_;
      const Vec3 rest = p.presented_at_rest ? Vec3(still_sum_ / still_n_) : position;
      const Eigen::Vector2d stood = p.presented_at_rest ? Eigen::Vector2d(still_person_sum_ / still_n_) : *person;
      const Eigen::Vector2d towards = receiver_.origin.head<2>() - stood;
      out = towards.norm() > 1e-6 && ((rest.head<2>() - stood).dot(towards.normalized()) >= p.presented_extent ||
                                      (rest.head<2>() - receiver_.origin.head<2>()).norm() <= p.presented_near);
    }
    presented_ = !latest_.reaching && out && stamp - *still_since_ >= p.presented_time;
    if (presented_) latest_.integrated_otp = position;
    history_.push_back(latest_);
    if (latest_.dynamic_otp) {
      dynamic_history_.push_back(*latest_.dynamic_otp);
      while (dynamic_history_.size() > kDynamicHistory) dynamic_history_.pop_front();
    }
  }
}

SceneOtp PredictionStage::scene() const { return to_scene(latest_, dynamic_history_); }

}  // namespace hs
