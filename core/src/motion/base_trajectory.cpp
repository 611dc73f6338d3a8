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
    tp.time_from_start = at;
    t.points.push_back(tp);
  }
  return t;
}

BaseTrajectory parse_base_trajectory(std::string_view text, const std::string& source,
                                     const std::array<KinematicChain, 2>& arms) {
  BaseTrajectory bt;
  bt.source = source;
  std::optional<Side> arm;
  double unit = 1.0;
  std::vector<std::pair<int, std::vector<double>>> raw;  // (line, duration + joint values)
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
      if (key == "name") bt.name = rest[0];
      if (key == "arm") {
        if (rest[0] == "right") arm = Side::kRight;
        else if (rest[0] == "left") arm = Side::kLeft;
        else fail("arm '" + rest[0] + "': expected right or left");
      }
      if (key == "units") {
        if (!raw.empty()) fail("'units' must come before the first point");
        if (rest[0] == "deg") unit = kPi / 180.0;
        else if (rest[0] == "rad") unit = 1.0;
        else fail("units '" + rest[0] + "': expected deg or rad");
      }
      continue;
    }
    if (key != "point") fail("unknown key '" + key + "' (expected name, arm, units or point)");
    std::vector<double> values;
    for (const auto& w : rest) {
      const auto x = parse_number(w);
      if (!x) fail("'" + w + "' is not a number");
      values.push_back(*x);
    }
    raw.emplace_back(line_no, values);
  }
  if (bt.name.empty()) throw InputError({source}, "no 'name'");
  if (!arm) throw InputError({source}, "no 'arm' (right or left)");
  if (raw.empty()) throw InputError({source}, "no 'point' lines");
  bt.arm = *arm;
  const KinematicChain& chain = arms[static_cast<std::size_t>(*arm)];
  for (const auto& [line, v] : raw) {
    const auto fail = [&, line = line](const std::string& what) { throw InputError({source, line}, what); };
    if (static_cast<int>(v.size()) != 1 + chain.dof())
      fail("expected a duration and " + std::to_string(chain.dof()) + " joint values, got " + std::to_string(v.size()) +
           " numbers");
    if (!(v[0] > 0)) fail("segment duration " + std::to_string(v[0]) + " s: must be positive");
    BaseTrajectory::Point p;
    p.duration = v[0];
    p.q = VecX(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) p.q[i] = v[static_cast<std::size_t>(i) + 1] * unit;
    for (int i = 0; i < chain.dof(); ++i)
      if (p.q[i] < chain.lower()[i] - 1e-9 || p.q[i] > chain.upper()[i] + 1e-9) {
        std::ostringstream m;
        m << chain.variable_names()[static_cast<std::size_t>(i)] << " = " << v[static_cast<std::size_t>(i) + 1]
          << (unit == 1.0 ? " rad" : " deg") << " is outside its limits [" << chain.lower()[i] / unit << ", "
          << chain.upper()[i] / unit << "]";
        fail(m.str());
      }
    bt.points.push_back(p);
  }
  bt.final_pose = chain.fk(bt.points.back().q);
  return bt;
}

std::pair<VecX, double> solve_position_ik(const KinematicChain& chain, const VecX& q_start, const Vec3& goal,
                                          int iterations, double damping) {
  VecX q = q_start.cwiseMax(chain.lower()).cwiseMin(chain.upper());
  Iso3 tip;
  Mat6X j(6, chain.dof());
  double error = 0;
  for (int it = 0; it < iterations; ++it) {
    chain.fk_jacobian(q, tip, j);
    const Vec3 e = goal - tip.translation();
    error = e.norm();
    if (error < 1e-5) break;
    // eq 7.5 on the position rows: dq = J^T (J J^T + lambda^2 I)^-1 e, steps of at most 5 cm
    const Eigen::Matrix<double, 3, Eigen::Dynamic> jp = j.topRows<3>();
    const Mat3 a = jp * jp.transpose() + damping * damping * Mat3::Identity();
    const Vec3 step = error > 0.05 ? Vec3(e * (0.05 / error)) : e;
    q = (q + jp.transpose() * a.ldlt().solve(step)).cwiseMax(chain.lower()).cwiseMin(chain.upper());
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
    for (auto& p : m.points) p.q = mirror.map(p.q);
    m.final_pose = chains_[static_cast<std::size_t>(m.arm)].fk(m.points.back().q);
    bts_.push_back(std::move(m));
  }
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
