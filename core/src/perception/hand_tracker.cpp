#include "hs/perception/hand_tracker.hpp"

#include "organized.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hs {

namespace {

std::unique_ptr<TrackStepper> make_stepper(TrackerBackend b) {
  return b == TrackerBackend::kPcl ? make_pcl_stepper() : make_organized_stepper();
}

}  // namespace

HandTracker::HandTracker(const RobotModel& model, const Params& params)
    : model_(model),
      params_(params),
      filter_(model, params.perception.self_filter),
      stepper_(make_stepper(params.perception.tracker.backend)),
      backend_(params.perception.tracker.backend) {
  if (auto t = model.link_index(params.model.frames.torso_upper)) torso_link_ = *t;
}

void HandTracker::set_params(const Params& params) {
  params_.perception.tracker = params.perception.tracker;
  params_.perception.self_filter.margin = params.perception.self_filter.margin;
  params_.perception.self_filter.filter_object = params.perception.self_filter.filter_object;
  params_.perception.self_filter.object_margin = params.perception.self_filter.object_margin;
  filter_.set_params(params.perception.self_filter);
  if (params.perception.tracker.backend != backend_) {
    backend_ = params.perception.tracker.backend;
    stepper_ = make_stepper(backend_);
  }
}

void HandTracker::start(Seconds now) {
  result_ = HandTrackResult{};
  result_.state = TrackState::kInitializing;
  start_time_ = now;
  queue_.clear();
  catching_up_ = false;
  catchup_budget_ = 0;
  misses_ = 0;
  frames_lost_ = 0;
  history_.clear();
  track_history_.clear();
  segment_starts_.clear();
  recent_.clear();
  drift_count_ = 0;
}

void HandTracker::stop() {
  result_.state = TrackState::kOff;
  queue_.clear();
  catching_up_ = false;
}

void HandTracker::set_robot(const std::vector<Iso3>& link_poses, const std::optional<Iso3>& carried_object) {
  filter_.update(link_poses);
  filter_.set_object(carried_object, params_.object.radius, params_.object.length);
  if (torso_link_ >= 0 && static_cast<std::size_t>(torso_link_) < link_poses.size())
    robot_torso_ = link_poses[static_cast<std::size_t>(torso_link_)].translation();
}

void HandTracker::set_person(const Vec3& position) { person_ = position; }

void HandTracker::add_keypoints(const SkeletonDetection& d, const Iso3& camera_pose) {
  const auto seen = [](const SkeletonDetection::Point& q) { return q.confidence > 0 && q.position.z() > 0; };
  // the person's torso for the recovery midpoint
  const auto& torso = d[Keypoint::kTorso];
  if (seen(torso)) person_ = camera_pose * torso.position;
  for (int k = 0; k < 2; ++k) {
    const bool right = k == 0;
    const auto& sh = d[right ? Keypoint::kRightShoulder : Keypoint::kLeftShoulder];
    if (seen(sh)) shoulder_[static_cast<std::size_t>(k)] = {d.stamp, camera_pose * sh.position};
    // the arm along its segments, whatever its bend (a rigid transform keeps lengths: camera frame)
    const auto& el = d[right ? Keypoint::kRightElbow : Keypoint::kLeftElbow];
    const auto& wr = d[right ? Keypoint::kRightWrist : Keypoint::kLeftWrist];
    const auto& hd = d[right ? Keypoint::kRightHand : Keypoint::kLeftHand];
    if (seen(sh) && seen(el) && seen(wr) && seen(hd)) {
      auto& lengths = arm_lengths_[static_cast<std::size_t>(k)];
      lengths.push_back((el.position - sh.position).norm() + (wr.position - el.position).norm() +
                        (hd.position - wr.position).norm());
      while (lengths.size() > kArmSamples) lengths.pop_front();
      if (lengths.size() >= 5) {  // the median, here rather than in every tracking step's arm test
        std::vector<double> v(lengths.begin(), lengths.end());
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        arm_[static_cast<std::size_t>(k)] = v[v.size() / 2];
      }
    }
  }
  if (seen(d[Keypoint::kRightHand]) || seen(d[Keypoint::kLeftHand]))
    hand_keypoints_stamp_ = std::max(hand_keypoints_stamp_, d.stamp);
  const bool waiting = result_.state == TrackState::kInitializing;
  const bool lost = result_.state == TrackState::kLost || result_.state == TrackState::kRecovering;
  if (!waiting && !lost) {
    if (d.stamp <= switch_checked_) return;
    switch_checked_ = d.stamp;
    const HandTrackerParams& p = params_.perception.tracker;
    const auto& mine = d[result_.hand == Side::kRight ? Keypoint::kRightHand : Keypoint::kLeftHand];
    const auto& other = d[result_.hand == Side::kRight ? Keypoint::kLeftHand : Keypoint::kRightHand];
    const bool mine_ok = mine.confidence > 0 && mine.position.z() > 0;
    const bool other_ok = other.confidence > 0 && other.position.z() > 0;
    // switch to the other hand when it is the one clearly held out towards the robot
    if (p.hand == TrackedHand::kAuto && mine_ok && other_ok) {
      const double dm = (camera_pose * mine.position - robot_torso_).head<2>().norm();
      const double dother = (camera_pose * other.position - robot_torso_).head<2>().norm();
      if (dother + p.switch_margin < dm) {
        ++result_.hand_switches;
        restart_from(camera_pose * other.position, d.stamp, result_.hand == Side::kRight ? Side::kLeft : Side::kRight);
        return;
      }
    }
    // drift: the keypoints disagree with where the track was when their image was taken
    if (!mine_ok) return;
    const auto then = position_at(d.stamp);
    if (!then) return;
    const Vec3 keypoint = camera_pose * mine.position;
    drift_count_ = (keypoint - *then).norm() > p.drift_threshold ? drift_count_ + 1 : 0;
    if (drift_count_ >= p.drift_detections) {
      ++result_.restarts;
      restart_from(keypoint, d.stamp, result_.hand);
    }
    return;
  }
  if (lost && d.stamp <= result_.stamp) return;  // older than the track's last estimate
  // only an image taken since the start: the depth frames queued from then lead from it to now
  if (waiting && d.stamp < start_time_ - 1e-6) return;
  // pick the hand
  const auto& r = d[Keypoint::kRightHand];
  const auto& l = d[Keypoint::kLeftHand];
  Side side = Side::kRight;
  switch (params_.perception.tracker.hand) {
    case TrackedHand::kRight: side = Side::kRight; break;
    case TrackedHand::kLeft: side = Side::kLeft; break;
    case TrackedHand::kAuto: {
      if (r.confidence <= 0 && l.confidence <= 0) return;
      if (r.confidence <= 0) side = Side::kLeft;
      else if (l.confidence > 0) {
        // the hand nearer the robot (the one that is held out); two hands hanging at the sides
        // differ by the keypoints' noise: then the right one, as most people's (the switch above
        // follows a left hand once it is held out)
        const double dr = (camera_pose * r.position - robot_torso_).head<2>().norm();
        const double dl = (camera_pose * l.position - robot_torso_).head<2>().norm();
        side = dl + params_.perception.tracker.pick_margin < dr ? Side::kLeft : Side::kRight;
      }
      break;
    }
  }
  const auto& k = side == Side::kRight ? r : l;
  if (k.confidence <= 0 || k.position.z() <= 0) return;  // no depth behind the keypoint
  result_.hand = side;
  result_.position = camera_pose * k.position;
  result_.velocity.setZero();
  result_.init_position = result_.position;
  result_.stamp = d.stamp;
  result_.state = TrackState::kTracking;
  result_.confidence = 0.5;
  misses_ = 0;
  anew_ = true;
  history_.clear();
  // the depth frames since the keypoints' image are processed to catch up: those queued while
  // waiting, or, for a lost track, those kept for re-tracking
  if (lost) {
    queue_.clear();
    for (const auto& c : recent_)
      if (c->stamp > d.stamp) queue_.push_back(c);
  }
  while (!queue_.empty() && queue_.front()->stamp < d.stamp) queue_.pop_front();
  catching_up_ = !queue_.empty();
  catchup_budget_ = 0;
}

std::optional<Vec3> HandTracker::position_at(Seconds stamp) const {
  if (track_history_.empty() || stamp < track_history_.front().first) return std::nullopt;
  // a track that holds its place (no believable hand near it) is still where it was last seen
  if (stamp > track_history_.back().first)
    return misses_ > 0 ? std::optional<Vec3>(track_history_.back().second) : std::nullopt;
  for (std::size_t i = 1; i < track_history_.size(); ++i) {
    const auto& [t1, p1] = track_history_[i];
    if (t1 < stamp) continue;
    const auto& [t0, p0] = track_history_[i - 1];
    if (t1 - t0 > kHistoryGap) {
      // a gap: it held its place at p0, unless it was lost and began anew at t1
      if (std::find(segment_starts_.begin(), segment_starts_.end(), t1) != segment_starts_.end()) return std::nullopt;
      return p0;
    }
    const double w = t1 > t0 ? (stamp - t0) / (t1 - t0) : 1.0;
    return p0 + (p1 - p0) * w;
  }
  return track_history_.back().second;
}

void HandTracker::restart_from(const Vec3& position, Seconds stamp, Side side) {
  result_.hand = side;
  result_.position = position;
  result_.velocity.setZero();
  result_.stamp = stamp;
  result_.state = TrackState::kTracking;
  misses_ = 0;
  drift_count_ = 0;
  history_.clear();
  track_history_.clear();
  segment_starts_.clear();
  // re-track the frames taken since
  queue_.clear();
  for (const auto& c : recent_)
    if (c->stamp >= stamp) queue_.push_back(c);
  catching_up_ = !queue_.empty();
  catchup_budget_ = 0;
}

bool HandTracker::within_arm_reach(const Vec3& position, Seconds stamp) const {
  const HandTrackerParams& p = params_.perception.tracker;
  const auto& sh = shoulder_[static_cast<std::size_t>(result_.hand)];
  if (!sh || std::abs(stamp - sh->first) > p.shoulder_max_age) return true;  // nothing to test against
  double reach = p.max_arm_reach;
  if (const auto arm = arm_length(result_.hand)) reach = std::min(reach, *arm + p.arm_margin);
  return (position - sh->second).norm() <= reach;
}

void HandTracker::add_cloud(const CloudPtr& cloud, Seconds now) {
  if (!cloud || result_.state == TrackState::kOff) return;
  const HandTrackerParams& p = params_.perception.tracker;
  if (result_.state == TrackState::kInitializing) {
    queue_.push_back(cloud);
    while (!queue_.empty() && cloud->stamp - queue_.front()->stamp > p.max_queue) queue_.pop_front();
    result_.queued = static_cast<int>(queue_.size());
    if (now - start_time_ >= p.init_timeout) {
      // no keypoints: initialise from depth alone
      result_.state = TrackState::kRecovering;
      queue_.clear();
      frames_lost_ = 0;
      process(cloud, now);
    }
    return;
  }
  if (catching_up_) {
    queue_.push_back(cloud);
    catchup_budget_ += p.catchup_speed;
    while (catchup_budget_ >= 1.0 && !queue_.empty()) {
      process(queue_.front(), now);
      queue_.pop_front();
      catchup_budget_ -= 1.0;
    }
    if (queue_.empty()) catching_up_ = false;
    result_.queued = static_cast<int>(queue_.size());
    return;
  }
  process(cloud, now);
}

void HandTracker::accept(const Vec3& surface, int boundary, const PointCloud& cloud, Seconds now, bool fresh) {
  const HandTrackerParams& p = params_.perception.tracker;
  // the camera sees the hand's near side: its centre lies a little further along the line of sight
  const Vec3 ray = (surface - cloud.camera_pose.translation()).normalized();
  const Vec3 position = surface + ray * p.view_offset;
  const double dt = std::clamp(cloud.stamp - result_.stamp, 1e-3, 0.5);
  const Vec3 v = fresh ? Vec3::Zero() : Vec3((position - result_.position) / dt);
  result_.velocity = fresh ? Vec3::Zero() : Vec3(p.velocity_smoothing * v + (1.0 - p.velocity_smoothing) * result_.velocity);
  result_.position = position;
  result_.boundary_points = boundary;
  result_.confidence = std::min(1.0, static_cast<double>(boundary) / (3.0 * p.min_points));
  result_.stamp = cloud.stamp;
  result_.state = TrackState::kTracking;
  if (!result_.init_position) result_.init_position = position;
  misses_ = 0;
  history_.push_back(position);
  track_history_.emplace_back(cloud.stamp, position);
  if (fresh || anew_) segment_starts_.push_back(cloud.stamp);
  anew_ = false;
  while (!track_history_.empty() && cloud.stamp - track_history_.front().first > p.rewind + 0.5) track_history_.pop_front();
  while (!segment_starts_.empty() && segment_starts_.front() < track_history_.front().first) segment_starts_.pop_front();
  while (history_.size() > 45) history_.pop_front();
  (void)now;
}

bool HandTracker::recover(const PointCloud& cloud, Seconds now) {
  const HandTrackerParams& p = params_.perception.tracker;
  // candidates: boundary points in the handover box, nearest the giver-receiver midpoint first
  const Vec3 lo = p.box_min, hi = p.box_max;
  const Vec3 box_centre = 0.5 * (lo + hi);
  const float box_radius = static_cast<float>(0.5 * (hi - lo).norm());
  std::vector<perception::CropPoint> in_box;
  int filtered = 0;
  perception::crop_organized(cloud, box_centre.cast<float>(), box_radius, filter_, in_box, filtered);
  std::vector<perception::CropPoint> candidates;
  const int stride = std::max(1, cloud.width / 212);  // ~212 columns whatever the resolution
  for (const auto& cp : in_box) {
    if (cp.u % stride || cp.v % stride) continue;
    const Vec3 q = cp.p.cast<double>();
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
    candidates.push_back(cp);
  }
  if (candidates.empty()) return false;
  std::vector<char> boundary;
  // boundary flags need the neighbours: classify within the full box set, then keep the strided ones
  perception::boundary_organized(cloud, in_box, p, boundary);
  std::vector<std::pair<double, Vec3>> ranked;
  const Vec3 person = person_ ? *person_ : Vec3(robot_torso_.x() + 1.2, robot_torso_.y(), robot_torso_.z());
  const Vec3 mid = 0.5 * (robot_torso_ + person);
  for (std::size_t i = 0; i < in_box.size(); ++i) {
    if (!boundary[i] || in_box[i].u % stride || in_box[i].v % stride) continue;
    const Vec3 q = in_box[i].p.cast<double>();
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
    ranked.emplace_back((q - mid).norm(), q);
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3> tried;
  for (const auto& [dist, q] : ranked) {
    if (tried.size() >= 30) break;
    if (std::any_of(tried.begin(), tried.end(), [&](const Vec3& t) { return (t - q).norm() < 0.06; })) continue;
    tried.push_back(q);
    const TrackStep s = stepper_->step(cloud, filter_, q, p, person_);
    if (!s.ok || s.crop_points == 0) continue;
    // hand-like: many boundary points (fingers, a limb's end); a close torso has few
    const double share = static_cast<double>(s.boundary_points) / static_cast<double>(s.crop_points);
    if (share < p.min_boundary_share) continue;
    if (!within_arm_reach(s.position, cloud.stamp)) continue;
    accept(s.position, s.boundary_points, cloud, now, true);
    result_.init_position = s.position;
    return true;
  }
  return false;
}

void HandTracker::process(const CloudPtr& cloud, Seconds now) {
  const auto start = std::chrono::steady_clock::now();
  const HandTrackerParams& p = params_.perception.tracker;
  ++result_.frames;
  if (recent_.empty() || cloud->stamp > recent_.back()->stamp) recent_.push_back(cloud);
  while (!recent_.empty() && cloud->stamp - recent_.front()->stamp > p.rewind) recent_.pop_front();
  if (result_.state == TrackState::kTracking) {
    const double dt = std::clamp(cloud->stamp - result_.stamp, 1e-3, 0.5);
    const Vec3 seed = result_.position + result_.velocity * dt;
    // the stepper works on the visible surface: seed it there
    const Vec3 ray = (seed - cloud->camera_pose.translation()).normalized();
    const TrackStep s = stepper_->step(*cloud, filter_, seed - ray * p.view_offset, p, person_);
    const bool plausible = s.ok && (s.position + ray * p.view_offset - result_.position).norm() / dt <= p.max_speed &&
                           within_arm_reach(s.position + ray * p.view_offset, cloud->stamp);
    if (plausible) {
      accept(s.position, s.boundary_points, *cloud, now, false);
    } else {
      // no (believable) hand at the new position: keep the old track, no random jumps
      ++misses_;
      result_.velocity *= 0.5;
      result_.confidence *= 0.7;
      if (misses_ > p.max_misses) {
        result_.state = TrackState::kLost;
        frames_lost_ = 0;
      }
    }
  } else if (result_.state == TrackState::kLost || result_.state == TrackState::kRecovering) {
    // while the keypoints see a hand they re-initialise the track (above); the search from depth
    // alone, a guess that can settle on the person's chest or shoulder, waits for them to fall silent
    const bool keypoints_flowing = hand_keypoints_stamp_ >= 0 && cloud->stamp - hand_keypoints_stamp_ < p.depth_recovery_after;
    if (frames_lost_++ % p.recovery_every == 0 && !keypoints_flowing) {
      result_.state = TrackState::kRecovering;
      recover(*cloud, now);
    }
  }
  result_.latency = now - cloud->stamp;
  last_step_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

SceneHandTrack HandTracker::scene() const {
  SceneHandTrack s;
  s.state = result_.state;
  s.init_position = result_.init_position;
  s.position = result_.position;
  s.velocity = result_.velocity;
  s.confidence = result_.confidence;
  s.latency = result_.latency;
  s.history.assign(history_.begin(), history_.end());
  return s;
}

}  // namespace hs
