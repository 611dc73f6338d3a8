#include "io/ros_messages.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace hs::rosmsg {

ros::Time TimeBase::to_ros(Seconds t) const {
  ros::Duration d;
  d.fromNSec(ns_from_seconds(t));
  return origin + d;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

msg::Header header(Seconds stamp, const std::string& frame, const TimeBase& tb) {
  msg::Header h;
  h.stamp = tb.to_ros(stamp);
  h.frame_id = ros_str(frame);
  return h;
}

// -- table clouds: one point per row, FLOAT32/FLOAT64 columns -------------------------------------

struct Column {
  const char* name;
  std::uint8_t type;  // msg::PointField::FLOAT32 or FLOAT64
};

std::size_t size_of(std::uint8_t type) { return type == msg::PointField::FLOAT64 ? 8 : 4; }

class TableWriter {
 public:
  TableWriter(std::initializer_list<Column> columns, std::size_t rows, msg::Header h) {
    msg_.header = std::move(h);
    std::uint32_t offset = 0;
    for (const Column& c : columns) {
      msg::PointField f;
      f.name = ros_str(c.name);
      f.offset = offset;
      f.datatype = c.type;
      f.count = 1;
      msg_.fields.push_back(f);
      offset += static_cast<std::uint32_t>(size_of(c.type));
    }
    msg_.height = 1;
    msg_.width = static_cast<std::uint32_t>(rows);
    msg_.point_step = offset;
    msg_.row_step = offset * msg_.width;
    msg_.is_dense = true;
    msg_.is_bigendian = false;
    msg_.data.assign(msg_.row_step, 0);
  }
  void set(std::size_t row, std::size_t column, double value) {
    const auto& f = msg_.fields[column];
    std::uint8_t* p = msg_.data.data() + row * msg_.point_step + f.offset;
    if (f.datatype == msg::PointField::FLOAT64) {
      std::memcpy(p, &value, 8);
    } else {
      const float v = static_cast<float>(value);
      std::memcpy(p, &v, 4);
    }
  }
  msg::PointCloud2 take() { return std::move(msg_); }

 private:
  msg::PointCloud2 msg_;
};

class TableReader {
 public:
  TableReader(const msg::PointCloud2& m, std::initializer_list<const char*> names) : m_(m) {
    if (m.is_bigendian) throw BadMessage("big-endian clouds are not supported");
    const std::size_t rows = static_cast<std::size_t>(m.width) * m.height;
    if (m.data.size() < rows * m.point_step) throw BadMessage("data holds fewer bytes than width x height x point_step");
    for (const char* n : names) {
      const msg::PointField* found = nullptr;
      for (const auto& f : m.fields)
        if (std::string_view(f.name) == n) found = &f;
      if (!found) throw BadMessage(std::string("no field '") + n + "'");
      if (found->datatype != msg::PointField::FLOAT32 && found->datatype != msg::PointField::FLOAT64)
        throw BadMessage(std::string("field '") + n + "' is not FLOAT32 or FLOAT64");
      if (found->offset + size_of(found->datatype) > m.point_step)
        throw BadMessage(std::string("field '") + n + "' lies outside the point");
      fields_.push_back(found);
    }
  }
  std::size_t rows() const { return static_cast<std::size_t>(m_.width) * m_.height; }
  double get(std::size_t row, std::size_t column) const {
    const auto* f = fields_[column];
    const std::uint8_t* p = m_.data.data() + row * m_.point_step + f->offset;
    if (f->datatype == msg::PointField::FLOAT64) {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }

 private:
  const msg::PointCloud2& m_;
  std::vector<const msg::PointField*> fields_;
};

bool has_field(const msg::PointCloud2& m, std::string_view name) {
  return std::any_of(m.fields.begin(), m.fields.end(), [&](const msg::PointField& f) { return std::string_view(f.name) == name; });
}

constexpr auto F32 = msg::PointField::FLOAT32;
constexpr auto F64 = msg::PointField::FLOAT64;

msg::Quaternion quaternion(const Mat3& r) {
  const Eigen::Quaterniond q(r);
  msg::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

Mat3 rotation(const msg::Quaternion& m) {
  Eigen::Quaterniond q(m.w, m.x, m.y, m.z);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-6) throw BadMessage("orientation is not a unit quaternion");
  return q.normalized().toRotationMatrix();
}

}  // namespace

// -- joint states ----------------------------------------------------------------------------------

msg::JointState to_msg(const JointStateSample& s, const std::vector<std::string>& names, const TimeBase& tb) {
  msg::JointState m;
  m.header = header(s.stamp, "", tb);
  for (const auto& n : names) m.name.push_back(ros_str(n));
  m.position.assign(s.position.data(), s.position.data() + s.position.size());
  m.velocity.assign(s.velocity.data(), s.velocity.data() + s.velocity.size());
  m.effort.assign(s.effort.data(), s.effort.data() + s.effort.size());
  return m;
}

JointStateSample from_msg(const msg::JointState& m, const std::vector<std::string>& names, const TimeBase& tb) {
  const std::size_t n = m.name.size();
  if (m.position.size() != n) throw BadMessage("position has " + std::to_string(m.position.size()) + " entries for " + std::to_string(n) + " names");
  if (!m.velocity.empty() && m.velocity.size() != n) throw BadMessage("velocity has " + std::to_string(m.velocity.size()) + " entries for " + std::to_string(n) + " names");
  if (!m.effort.empty() && m.effort.size() != n) throw BadMessage("effort has " + std::to_string(m.effort.size()) + " entries for " + std::to_string(n) + " names");
  JointStateSample s;
  s.stamp = tb.from_ros(m.header.stamp);
  const auto count = static_cast<Eigen::Index>(names.size());
  s.position = VecX::Constant(count, kNaN);
  s.velocity = VecX::Constant(count, kNaN);
  s.effort = VecX::Constant(count, kNaN);
  // the common case: the message lists exactly the model's joints in the model's order
  const bool same_order = std::equal(m.name.begin(), m.name.end(), names.begin(), names.end(),
                                      [](const String& a, const std::string& b) { return std::string_view(a) == b; });
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Index k = static_cast<Eigen::Index>(i);
    if (!same_order) {
      const auto it = std::find(names.begin(), names.end(), std::string_view(m.name[i]));
      if (it == names.end()) continue;
      k = it - names.begin();
    }
    s.position[k] = m.position[i];
    if (!m.velocity.empty()) s.velocity[k] = m.velocity[i];
    if (!m.effort.empty()) s.effort[k] = m.effort[i];
  }
  return s;
}

// -- wrenches ------------------------------------------------------------------------------------------

msg::WrenchStamped to_msg(const WrenchSample& w, const std::string& frame, const TimeBase& tb) {
  msg::WrenchStamped m;
  m.header = header(w.stamp, frame, tb);
  m.wrench.force.x = w.force.x();
  m.wrench.force.y = w.force.y();
  m.wrench.force.z = w.force.z();
  m.wrench.torque.x = w.torque.x();
  m.wrench.torque.y = w.torque.y();
  m.wrench.torque.z = w.torque.z();
  return m;
}

WrenchSample from_msg(const msg::WrenchStamped& m, Side side, const TimeBase& tb) {
  WrenchSample w;
  w.stamp = tb.from_ros(m.header.stamp);
  w.side = side;
  w.force = {m.wrench.force.x, m.wrench.force.y, m.wrench.force.z};
  w.torque = {m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z};
  if (!w.force.allFinite() || !w.torque.allFinite()) throw BadMessage("force or torque is not finite");
  return w;
}

// -- depth clouds ----------------------------------------------------------------------------------------

msg::PointCloud2 to_msg(const PointCloud& c, const TimeBase& tb) {
  msg::PointCloud2 m;
  m.header = header(c.stamp, c.frame, tb);
  m.height = static_cast<std::uint32_t>(c.height);
  m.width = static_cast<std::uint32_t>(c.width);
  for (const char* n : {"x", "y", "z"}) {
    msg::PointField f;
    f.name = ros_str(n);
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = F32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.point_step = 12;
  m.row_step = 12 * m.width;
  m.is_bigendian = false;
  m.is_dense = false;  // NaN where the camera saw nothing
  m.data.resize(c.points.size() * 12);
  static_assert(sizeof(Eigen::Vector3f) == 12);
  std::memcpy(m.data.data(), c.points.data(), m.data.size());
  return m;
}

msg::CameraInfo camera_info(const PointCloud& c, const TimeBase& tb) {
  msg::CameraInfo m;
  m.header = header(c.stamp, c.frame, tb);
  m.width = static_cast<std::uint32_t>(c.width);
  m.height = static_cast<std::uint32_t>(c.height);
  m.distortion_model = ros_str("plumb_bob");
  m.D = {0, 0, 0, 0, 0};
  m.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return m;
}

msg::TransformStamped camera_transform(const PointCloud& c, const std::string& base_frame, const TimeBase& tb) {
  msg::TransformStamped m;
  m.header = header(c.stamp, base_frame, tb);
  m.child_frame_id = ros_str(c.frame);
  const Vec3 p = c.camera_pose.translation();
  m.transform.translation.x = p.x();
  m.transform.translation.y = p.y();
  m.transform.translation.z = p.z();
  m.transform.rotation = quaternion(c.camera_pose.linear());
  return m;
}

PointCloud from_msg(const msg::PointCloud2& m, const Iso3& camera_pose, const msg::CameraInfo* info,
                    const TimeBase& tb) {
  if (m.is_bigendian) throw BadMessage("big-endian clouds are not supported");
  int ox = -1, oy = -1, oz = -1;
  for (const auto& f : m.fields) {
    if (f.datatype != F32) continue;
    if (std::string_view(f.name) == "x") ox = static_cast<int>(f.offset);
    if (std::string_view(f.name) == "y") oy = static_cast<int>(f.offset);
    if (std::string_view(f.name) == "z") oz = static_cast<int>(f.offset);
  }
  if (ox < 0 || oy < 0 || oz < 0) throw BadMessage("needs FLOAT32 fields x, y and z");
  if (m.point_step < 12 || static_cast<std::uint32_t>(std::max({ox, oy, oz})) + 4 > m.point_step)
    throw BadMessage("point_step " + std::to_string(m.point_step) + " is smaller than its fields");
  const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
  if (m.row_step < m.width * m.point_step || m.data.size() < static_cast<std::size_t>(m.row_step) * m.height)
    throw BadMessage("data holds " + std::to_string(m.data.size()) + " bytes, fewer than " + std::to_string(m.height) +
                     " rows of " + std::to_string(m.row_step));
  PointCloud c;
  c.stamp = tb.from_ros(m.header.stamp);
  c.frame = str(m.header.frame_id);
  c.width = static_cast<int>(m.width);
  c.height = static_cast<int>(m.height);
  c.camera_pose = camera_pose;
  c.points.resize(n);
  if (m.point_step == 12 && ox == 0 && oy == 4 && oz == 8 && m.row_step == 12 * m.width) {
    std::memcpy(static_cast<void*>(c.points.data()), m.data.data(), n * 12);  // our own layout: one copy
  } else {
    for (std::uint32_t v = 0; v < m.height; ++v)
      for (std::uint32_t u = 0; u < m.width; ++u) {
        const std::uint8_t* p = m.data.data() + static_cast<std::size_t>(v) * m.row_step + u * m.point_step;
        Eigen::Vector3f& q = c.points[static_cast<std::size_t>(v) * m.width + u];
        std::memcpy(&q.x(), p + ox, 4);
        std::memcpy(&q.y(), p + oy, 4);
        std::memcpy(&q.z(), p + oz, 4);
      }
  }
  if (info && info->K[0] > 0) {
    c.fx = info->K[0];
    c.cx = info->K[2];
    c.fy = info->K[4];
    c.cy = info->K[5];
  }
  return c;
}

msg::PointCloud2 exact_pose_to_msg(const Iso3& pose, Seconds stamp, const std::string& child_frame, const TimeBase& tb) {
  TableWriter t({{"r00", F64}, {"r01", F64}, {"r02", F64}, {"tx", F64}, {"r10", F64}, {"r11", F64}, {"r12", F64},
                 {"ty", F64}, {"r20", F64}, {"r21", F64}, {"r22", F64}, {"tz", F64}},
                1, header(stamp, child_frame, tb));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) t.set(0, static_cast<std::size_t>(4 * r + c), pose.matrix()(r, c));
  return t.take();
}

Iso3 exact_pose_from_msg(const msg::PointCloud2& m) {
  const TableReader t(m, {"r00", "r01", "r02", "tx", "r10", "r11", "r12", "ty", "r20", "r21", "r22", "tz"});
  if (t.rows() != 1) throw BadMessage("a pose table has one row, this one " + std::to_string(t.rows()));
  Iso3 pose = Iso3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = t.get(0, static_cast<std::size_t>(4 * r + c));
  if (!pose.matrix().allFinite()) throw BadMessage("the pose is not finite");
  if (!(pose.linear().transpose() * pose.linear()).isApprox(Mat3::Identity(), 1e-6)) throw BadMessage("the rotation is not orthonormal");
  return pose;
}

// -- tables ----------------------------------------------------------------------------------------------------

msg::PointCloud2 to_msg(const SkeletonDetection& s, const TimeBase& tb) {
  TableWriter t({{"x", F64}, {"y", F64}, {"z", F64}, {"u", F32}, {"v", F32}, {"confidence", F32}, {"person", F32},
                 {"arrival", F64}},
                kNumKeypoints, header(s.stamp, s.frame, tb));
  for (std::size_t k = 0; k < kNumKeypoints; ++k) {
    const auto& p = s.points[k];
    const double row[] = {p.position.x(), p.position.y(), p.position.z(), p.pixel.x(), p.pixel.y(), p.confidence,
                          static_cast<double>(s.person_id), s.arrival};
    for (std::size_t c = 0; c < std::size(row); ++c) t.set(k, c, row[c]);
  }
  return t.take();
}

SkeletonDetection skeleton_from_msg(const msg::PointCloud2& m, Seconds arrival, const TimeBase& tb) {
  const TableReader t(m, {"x", "y", "z", "u", "v", "confidence", "person"});
  if (t.rows() != kNumKeypoints)
    throw BadMessage("a skeleton has " + std::to_string(kNumKeypoints) + " keypoints, this one " + std::to_string(t.rows()));
  SkeletonDetection s;
  s.stamp = tb.from_ros(m.header.stamp);
  s.arrival = has_field(m, "arrival") ? TableReader(m, {"arrival"}).get(0, 0) : arrival;
  s.frame = str(m.header.frame_id);
  s.person_id = static_cast<int>(t.get(0, 6));
  for (std::size_t k = 0; k < kNumKeypoints; ++k) {
    auto& p = s.points[k];
    p.position = {t.get(k, 0), t.get(k, 1), t.get(k, 2)};
    p.pixel = {static_cast<float>(t.get(k, 3)), static_cast<float>(t.get(k, 4))};
    p.confidence = static_cast<float>(t.get(k, 5));
  }
  return s;
}

msg::PointCloud2 to_msg(const std::vector<FaceDetection>& faces, Seconds stamp, const std::string& base_frame,
                                const TimeBase& tb) {
  TableWriter t({{"x", F64}, {"y", F64}, {"z", F64}, {"gaze_x", F64}, {"gaze_y", F64}, {"gaze_z", F64},
                 {"confidence", F32}, {"person", F32}, {"stamp_offset", F64}, {"arrival", F64}},
                faces.size(), header(stamp, base_frame, tb));
  for (std::size_t r = 0; r < faces.size(); ++r) {
    const FaceDetection& f = faces[r];
    // each face's own capture time relative to the message's: one message can hold faces seen at different times
    const double row[] = {f.position.x(), f.position.y(), f.position.z(), f.gaze.x(), f.gaze.y(), f.gaze.z(),
                          f.confidence, static_cast<double>(f.person_id),
                          seconds_from_ns(ns_from_seconds(f.stamp) - ns_from_seconds(stamp)), f.arrival};
    for (std::size_t c = 0; c < std::size(row); ++c) t.set(r, c, row[c]);
  }
  return t.take();
}

std::vector<FaceDetection> faces_from_msg(const msg::PointCloud2& m, Seconds arrival, const TimeBase& tb) {
  const TableReader t(m, {"x", "y", "z", "gaze_x", "gaze_y", "gaze_z", "confidence", "person"});
  const std::int64_t stamp_ns = (m.header.stamp - tb.origin).toNSec();
  std::vector<FaceDetection> out(t.rows());
  const bool with_offset = has_field(m, "stamp_offset");
  std::optional<TableReader> offsets, arrivals;
  if (with_offset) offsets.emplace(m, std::initializer_list<const char*>{"stamp_offset"});
  if (has_field(m, "arrival")) arrivals.emplace(m, std::initializer_list<const char*>{"arrival"});
  for (std::size_t r = 0; r < out.size(); ++r) {
    FaceDetection& f = out[r];
    f.stamp = seconds_from_ns(stamp_ns + (offsets ? ns_from_seconds(offsets->get(r, 0)) : 0));
    f.arrival = arrivals ? arrivals->get(r, 0) : arrival;
    f.position = {t.get(r, 0), t.get(r, 1), t.get(r, 2)};
    f.gaze = {t.get(r, 3), t.get(r, 4), t.get(r, 5)};
    f.confidence = static_cast<float>(t.get(r, 6));
    f.person_id = static_cast<int>(t.get(r, 7));
  }
  return out;
}

msg::PointCloud2 to_msg(const std::vector<PersonTrack>& people, Seconds stamp, const std::string& base_frame,
                                const TimeBase& tb) {
  TableWriter t({{"x", F64}, {"y", F64}, {"vx", F64}, {"vy", F64}, {"id", F32}, {"stamp_offset", F64}}, people.size(),
                header(stamp, base_frame, tb));
  for (std::size_t r = 0; r < people.size(); ++r) {
    const PersonTrack& p = people[r];
    const double row[] = {p.position.x(), p.position.y(), p.velocity.x(), p.velocity.y(), static_cast<double>(p.id),
                          seconds_from_ns(ns_from_seconds(p.stamp) - ns_from_seconds(stamp))};
    for (std::size_t c = 0; c < std::size(row); ++c) t.set(r, c, row[c]);
  }
  return t.take();
}

std::vector<PersonTrack> people_from_msg(const msg::PointCloud2& m, const TimeBase& tb) {
  const TableReader t(m, {"x", "y", "vx", "vy", "id"});
  const bool with_offset = has_field(m, "stamp_offset");
  std::optional<TableReader> offsets;
  if (with_offset) offsets.emplace(m, std::initializer_list<const char*>{"stamp_offset"});
  const std::int64_t stamp_ns = (m.header.stamp - tb.origin).toNSec();
  std::vector<PersonTrack> out(t.rows());
  for (std::size_t r = 0; r < out.size(); ++r) {
    PersonTrack& p = out[r];
    p.stamp = seconds_from_ns(stamp_ns + (offsets ? ns_from_seconds(offsets->get(r, 0)) : 0));
    p.position = {t.get(r, 0), t.get(r, 1)};
    p.velocity = {t.get(r, 2), t.get(r, 3)};
    p.id = static_cast<int>(t.get(r, 4));
  }
  return out;
}

// -- poses and points ----------------------------------------------------------------------------------------------

msg::PoseStamped to_msg(const Iso3& pose, Seconds stamp, const std::string& frame, const TimeBase& tb) {
  msg::PoseStamped m;
  m.header = header(stamp, frame, tb);
  m.pose.position.x = pose.translation().x();
  m.pose.position.y = pose.translation().y();
  m.pose.position.z = pose.translation().z();
  m.pose.orientation = quaternion(pose.linear());
  return m;
}

Iso3 from_msg(const msg::Pose& m) {
  Iso3 pose = Iso3::Identity();
  pose.linear() = rotation(m.orientation);
  pose.translation() = Vec3(m.position.x, m.position.y, m.position.z);
  if (!pose.translation().allFinite()) throw BadMessage("position is not finite");
  return pose;
}

Iso3 from_msg(const msg::Transform& m) {
  Iso3 pose = Iso3::Identity();
  pose.linear() = rotation(m.rotation);
  pose.translation() = Vec3(m.translation.x, m.translation.y, m.translation.z);
  if (!pose.translation().allFinite()) throw BadMessage("translation is not finite");
  return pose;
}

msg::PointStamped to_msg(const Vec3& p, Seconds stamp, const std::string& frame, const TimeBase& tb) {
  msg::PointStamped m;
  m.header = header(stamp, frame, tb);
  m.point.x = p.x();
  m.point.y = p.y();
  m.point.z = p.z();
  return m;
}

// -- commands ---------------------------------------------------------------------------------------------------------

msg::JointTrajectory to_msg(const JointTrajectory& t) {
  msg::JointTrajectory m;
  // stamp zero: start now, replacing whatever the controller runs (what the stack means)
  m.header.stamp = ros::Time(0, 0);
  for (const auto& j : t.joints) m.joint_names.push_back(ros_str(j));
  for (const TrajectoryPoint& p : t.points) {
    msg::JointTrajectoryPoint q;
    q.positions.assign(p.positions.data(), p.positions.data() + p.positions.size());
    q.velocities.assign(p.velocities.data(), p.velocities.data() + p.velocities.size());
    ros::Duration d;
    d.fromNSec(ns_from_seconds(p.time_from_start));
    q.time_from_start = d;
    m.points.push_back(std::move(q));
  }
  return m;
}

JointTrajectory from_msg(const msg::JointTrajectory& m, const std::string& controller) {
  JointTrajectory t;
  t.controller = controller;
  for (const auto& j : m.joint_names) t.joints.push_back(str(j));
  for (std::size_t k = 0; k < m.points.size(); ++k) {
    const auto& q = m.points[k];
    TrajectoryPoint p;
    p.positions = Eigen::Map<const VecX>(q.positions.data(), static_cast<Eigen::Index>(q.positions.size()));
    p.velocities = Eigen::Map<const VecX>(q.velocities.data(), static_cast<Eigen::Index>(q.velocities.size()));
    p.time_from_start = seconds_from_ns(q.time_from_start.toNSec());
    t.points.push_back(std::move(p));
  }
  return t;
}

namespace {
constexpr std::string_view kHandActions[] = {"open", "close", "stop"};
}

msg::StringMsg to_msg(const HandCommand& h) {
  msg::StringMsg m;
  m.data = ros_str(nlohmann::json{{"side", std::string(to_string(h.side))},
                          {"action", std::string(kHandActions[static_cast<int>(h.action)])},
                          {"stiffness", h.stiffness}}
               .dump());
  return m;
}

HandCommand hand_command_from_msg(const msg::StringMsg& m) {
  const auto j = nlohmann::json::parse(str(m.data), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw BadMessage("hand command is not a JSON object");
  HandCommand h;
  const std::string side = j.value("side", "");
  if (side != "right" && side != "left") throw BadMessage("hand command side must be \"right\" or \"left\"");
  h.side = side == "right" ? Side::kRight : Side::kLeft;
  const std::string action = j.value("action", "");
  const auto it = std::find(std::begin(kHandActions), std::end(kHandActions), action);
  if (it == std::end(kHandActions)) throw BadMessage("hand command action must be open, close or stop");
  h.action = static_cast<HandCommand::Action>(it - std::begin(kHandActions));
  if (!j.contains("stiffness") || !j["stiffness"].is_number()) throw BadMessage("hand command needs a number \"stiffness\"");
  h.stiffness = j["stiffness"].get<double>();
  if (!(h.stiffness >= 0 && h.stiffness <= 1)) throw BadMessage("hand command stiffness must be in [0, 1]");
  return h;
}

std::string controller_topic(const std::string& topic_pattern, const std::string& controller) {
  static constexpr std::string_view kSlot = "{controller}";
  std::string topic = topic_pattern;
  const auto at = topic.find(kSlot);
  if (at != std::string::npos) topic.replace(at, kSlot.size(), controller);
  return topic;
}

// -- operator ---------------------------------------------------------------------------------------------------------

msg::Joy to_msg(const OperatorInput& op, Seconds stamp, const TimeBase& tb) {
  msg::Joy m;
  m.header = header(stamp, "", tb);
  m.buttons = {op.start ? 1 : 0, op.emergency_stop ? 1 : 0, op.release ? 1 : 0};
  return m;
}

OperatorInput operator_from_msg(const msg::Joy& m) {
  OperatorInput op;
  const auto pressed = [&](std::size_t i) { return i < m.buttons.size() && m.buttons[i] != 0; };
  op.start = pressed(0);
  op.emergency_stop = pressed(1);
  op.release = pressed(2);
  return op;
}

}  // namespace hs::rosmsg
