#include "hs/motion/base_trajectory.hpp"

#include "hs/common/error.hpp"
#include "hs/common/text.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

namespace hs {

double BaseTrajectory::duration() const {
  double d = 0;
  for (const Point& p : points) d += p.duration;
  return d;
}

JointTrajectory BaseTrajectory::to_trajectory(const KinematicChain& chain, const std::string& controller) const {
  JointTrajectory t;
  t.controller = controller;
  t.joints = chain.variable_names();
  double at = 0;
  for (const Point& p : points) {
    at += p.duration;
    TrajectoryPoint tp;
    tp.positions = p.q;
    tp.velocities = p.velocity;
    tp.time_from_start = at;
    t.points.push_back(tp);
  }
  return t;
}

namespace {

// The common part of *.bt and *.pose files: name, arm, units and the numeric lines of one key.
struct ArmFile {
  std::string name;
  std::optional<Side> arm;
  double unit = 1.0;  // file unit -> rad
  std::vector<std::pair<int, std::vector<double>>> lines;  // (line, numbers) of the value key
};

ArmFile read_arm_file(std::string_view text, const std::string& source, const std::string& value_key) {
  ArmFile f;
  std::istringstream in{std::string(text)};
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    const auto fail = [&](const std::string& what) { throw InputError({source, line_no}, what); };
    std::vector<std::string> rest;
    for (std::string w; words >> w;) rest.push_back(w);
    if (key == "name" || key == "arm" || key == "units") {
      if (rest.size() != 1) fail("'" + key + "' takes one value");
      if (key == "name") f.name = rest[0];
      if (key == "arm") {
        if (rest[0] == "right") f.arm = Side::kRight;
        else if (rest[0] == "left") f.arm = Side::kLeft;
        else fail("arm '" + rest[0] + "': expected right or left");
      }
      if (key == "units") {
        if (!f.lines.empty()) fail("'units' must come before the first " + value_key);
        if (rest[0] == "deg") f.unit = kPi / 180.0;
        else if (rest[0] == "rad") f.unit = 1.0;
        else fail("units '" + rest[0] + "': expected deg or rad");
      }
      continue;
    }
    if (key != value_key) fail("unknown key '" + key + "' (expected name, arm, units or " + value_key + ")");
    std::vector<double> values;
    for (const auto& w : rest) {
      const auto x = parse_number(w);
      if (!x) fail("'" + w + "' is not a number");
      values.push_back(*x);
    }
    f.lines.emplace_back(line_no, values);
  }
  if (f.name.empty()) throw InputError({source}, "no 'name'");
  if (!f.arm) throw InputError({source}, "no 'arm' (right or left)");
  if (f.lines.empty()) throw InputError({source}, "no '" + value_key + "' lines");
  return f;
}

// Joint values (file units) of one line -> rad, inside the chain's limits.
template <class Fail>
VecX joint_values(const KinematicChain& chain, const double* v, double unit, Fail&& fail) {
  VecX q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    q[i] = v[i] * unit;
    if (q[i] < chain.lower()[i] - 1e-9 || q[i] > chain.upper()[i] + 1e-9) {
      std::ostringstream m;
      m << chain.variable_names()[static_cast<std::size_t>(i)] << " = " << v[i] << (unit == 1.0 ? " rad" : " deg")
        << " is outside its limits [" << chain.lower()[i] / unit << ", " << chain.upper()[i] / unit << "]";
      fail(m.str());
    }
  }
  return q;
}

}  // namespace

double hermite_peak_speed(double p0, double v0, double p1, double v1, double d) {
  // dp/dt = a s^2 + b s + c over s in [0, 1] (cubic Hermite basis, derivative divided by d)
  const double a = (6 * (p0 - p1) + 3 * d * (v0 + v1)) / d;
  const double b = (6 * (p1 - p0) - d * (4 * v0 + 2 * v1)) / d;
  const double c = v0;
  double peak = std::max(std::abs(v0), std::abs(v1));
  if (std::abs(a) > 1e-12) {
    const double s = -b / (2 * a);
    if (s > 0 && s < 1) peak = std::max(peak, std::abs((a * s + b) * s + c));
  }
  return peak;
}

BaseTrajectory parse_base_trajectory(std::string_view text, const std::string& source,
                                     const std::array<KinematicChain, 2>& arms) {
  const ArmFile f = read_arm_file(text, source, "point");
  BaseTrajectory bt;
  bt.source = source;
  bt.name = f.name;
  bt.arm = *f.arm;
  const double unit = f.unit;
  const KinematicChain& chain = arms[static_cast<std::size_t>(bt.arm)];
  std::vector<int> point_lines;
  for (const auto& [line, v] : f.lines) {
    point_lines.push_back(line);
    const auto fail = [&, line = line](const std::string& what) { throw InputError({source, line}, what); };
    if (static_cast<int>(v.size()) != 1 + chain.dof())
      fail("expected a duration and " + std::to_string(chain.dof()) + " joint values, got " + std::to_string(v.size()) +
           " numbers");
    if (!(v[0] > 0)) fail("segment duration " + std::to_string(v[0]) + " s: must be positive");
    BaseTrajectory::Point p;
    p.duration = v[0];
    p.q = joint_values(chain, v.data() + 1, unit, fail);
    bt.points.push_back(p);
  }
  // the waypoint velocities the BT is sent with: the mean of the neighbouring segments' slopes,
  // zero where the motion turns and at the end; then each segment's spline must stay within the
  // URDF speed limits at its peak (the first segment starts at rest in the zero pose, where BTs start)
  const std::size_t n = bt.points.size();
  for (std::size_t k = 0; k < n; ++k) {
    auto& pk = bt.points[k];
    pk.velocity = VecX::Zero(chain.dof());
    if (k + 1 == n) continue;
    const VecX from = k == 0 ? VecX::Zero(chain.dof()) : bt.points[k - 1].q;
    const VecX s0 = (pk.q - from) / pk.duration, s1 = (bt.points[k + 1].q - pk.q) / bt.points[k + 1].duration;
    for (int i = 0; i < chain.dof(); ++i) pk.velocity[i] = s0[i] * s1[i] <= 0 ? 0.0 : 0.5 * (s0[i] + s1[i]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto& pk = bt.points[k];
    const VecX q0 = k == 0 ? VecX::Zero(chain.dof()) : bt.points[k - 1].q;
    const VecX v0 = k == 0 ? VecX::Zero(chain.dof()) : bt.points[k - 1].velocity;
    for (int i = 0; i < chain.dof(); ++i) {
      const double peak = hermite_peak_speed(q0[i], v0[i], pk.q[i], pk.velocity[i], pk.duration);
      if (chain.max_velocity()[i] > 0 && peak > chain.max_velocity()[i] + 1e-9) {
        std::ostringstream m;
        m << chain.variable_names()[static_cast<std::size_t>(i)] << " peaks at " << peak / unit
          << (unit == 1.0 ? " rad/s" : " deg/s") << " in the segment to this point, above its limit "
          << chain.max_velocity()[i] / unit << (k == 0 ? " (the first segment starts at rest in the zero pose)" : "");
        throw InputError({source, point_lines[k]}, m.str());
      }
    }
  }
  bt.final_pose = chain.fk(bt.points.back().q);
  return bt;
}

ArmPose parse_arm_pose(std::string_view text, const std::string& source, const std::array<KinematicChain, 2>& arms) {
  const ArmFile f = read_arm_file(text, source, "pose");
  if (f.lines.size() != 1) throw InputError({source, f.lines[1].first}, "a pose file holds one 'pose' line");
  const auto& [line, v] = f.lines.front();
  const auto fail = [&, line = line](const std::string& what) { throw InputError({source, line}, what); };
  const KinematicChain& chain = arms[static_cast<std::size_t>(*f.arm)];
  if (static_cast<int>(v.size()) != chain.dof())
    fail("expected " + std::to_string(chain.dof()) + " joint values, got " + std::to_string(v.size()));
  return ArmPose{f.name, *f.arm, joint_values(chain, v.data(), f.unit, fail), source};
}

std::pair<VecX, double> solve_position_ik(const KinematicChain& chain, const VecX& q_start, const Vec3& goal,
                                          int iterations, double damping, const VecX* lower, const VecX* upper) {
  const VecX lo = lower ? VecX(lower->cwiseMax(chain.lower())) : chain.lower();
  const VecX hi = upper ? VecX(upper->cwiseMin(chain.upper())) : chain.upper();
  VecX q = q_start.cwiseMax(lo).cwiseMin(hi);
  Iso3 tip;
  Mat6X j(6, chain.dof());
  double error = 0;
  for (int it = 0; it < iterations; ++it) {
    chain.fk_jacobian(q, tip, j);
    const Vec3 e = goal - tip.translation();
    error = e.norm();
    if (error < 1e-5) break;
    // eq 7.5 on the position rows: dq = J^T (J J^T + lambda^2 I)^-1 e, steps of at most 5 cm; a
    // joint on a bound that the step would push past is left out of the step (its column zeroed)
    Eigen::Matrix<double, 3, Eigen::Dynamic> jp = j.topRows<3>();
    const Vec3 step = error > 0.05 ? Vec3(e * (0.05 / error)) : e;
    VecX dq;
    for (int pass = 0; pass < chain.dof(); ++pass) {
      const Mat3 a = jp * jp.transpose() + damping * damping * Mat3::Identity();
      dq = jp.transpose() * a.ldlt().solve(step);
      bool dropped = false;
      for (int i = 0; i < chain.dof(); ++i) {
        const bool pushes = (q[i] >= hi[i] - 1e-12 && dq[i] > 0) || (q[i] <= lo[i] + 1e-12 && dq[i] < 0);
        if (pushes && jp.col(i).squaredNorm() > 0) {
          jp.col(i).setZero();
          dropped = true;
        }
      }
      if (!dropped) break;
    }
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  error = (goal - chain.fk(q).translation()).norm();
  return {q, error};
}

BtDatabase::BtDatabase(const RobotModel& model, const Params& params, const std::filesystem::path& directory) {
  const FrameNames& f = params.model.frames;
  chains_ = {model.chain(f.torso_upper, f.handover_right), model.chain(f.torso_upper, f.handover_left)};
  const ChainMirror mirror(chains_[0], chains_[1]);
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(directory, ec))
    if (e.path().extension() == ".bt") files.push_back(e.path());
  if (ec) throw InputError({directory.string()}, "cannot read the base-trajectory directory: " + ec.message());
  if (files.empty()) throw InputError({directory.string()}, "no base trajectories (*.bt)");
  std::sort(files.begin(), files.end());
  std::set<std::pair<int, std::string>> names;
  for (const auto& file : files) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    BaseTrajectory bt = parse_base_trajectory(text.str(), file.string(), chains_);
    if (!names.insert({static_cast<int>(bt.arm), bt.name}).second)
      throw InputError({file.string()}, "a base trajectory '" + bt.name + "' for this arm exists already");
    bts_.push_back(std::move(bt));
  }
  // the mirror images, unless that arm has its own BT of the same name
  const std::size_t own = bts_.size();
  for (std::size_t i = 0; i < own; ++i) {
    BaseTrajectory m = bts_[i];
    m.arm = m.arm == Side::kRight ? Side::kLeft : Side::kRight;
    if (names.count({static_cast<int>(m.arm), m.name})) continue;
    m.mirrored = true;
    for (auto& p : m.points) {
      p.q = mirror.map(p.q);
      p.velocity = mirror.map(p.velocity);
    }
    m.final_pose = chains_[static_cast<std::size_t>(m.arm)].fk(m.points.back().q);
    bts_.push_back(std::move(m));
  }
  // the ready pose, given for one arm and mirrored for the other
  const auto ready_file = directory / "ready.pose";
  std::ifstream in(ready_file);
  if (!in) throw InputError({ready_file.string()}, "cannot read the ready pose");
  std::stringstream text;
  text << in.rdbuf();
  const ArmPose ready = parse_arm_pose(text.str(), ready_file.string(), chains_);
  const auto side = static_cast<std::size_t>(ready.arm);
  ready_[side] = ready.q;
  ready_[1 - side] = mirror.map(ready.q);
}

std::optional<BtSelection> BtDatabase::select(Side arm, const Vec3& goal, const BaseTrajectoryParams& p) const {
  BtSelection best;
  const Vec3 target = goal + p.p_offset;
  for (std::size_t i = 0; i < bts_.size(); ++i) {
    if (bts_[i].arm != arm) continue;
    const double eps = (bts_[i].p_final() - target).norm();  // eq 7.1
    if (best.index < 0 || eps < best.epsilon) {
      best.index = static_cast<int>(i);
      best.epsilon = eps;
    }
  }
  if (best.index < 0) return std::nullopt;
  // goal validation: an IK solution, from the selected BT's end first (the adaption starts there),
  // then from the other BTs' ends of this arm
  const auto& chain = chains_[static_cast<std::size_t>(arm)];
  std::vector<std::size_t> starts{static_cast<std::size_t>(best.index)};
  for (std::size_t i = 0; i < bts_.size(); ++i)
    if (bts_[i].arm == arm && i != starts.front()) starts.push_back(i);
  VecX q;
  double error = 1e9;
  for (std::size_t i : starts) {
    std::tie(q, error) = solve_position_ik(chain, bts_[i].points.back().q, goal, p.ik_iterations, p.ik_damping);
    if (error <= p.ik_tolerance) break;
  }
  if (error > p.ik_tolerance) return std::nullopt;
  best.ik_solution = q;
  return best;
}

}  // namespace hs
