#include "hs/model/chain.hpp"

#include "hs/common/error.hpp"
#include "model_impl.hpp"

#include <kdl/chain.hpp>

#include <algorithm>
#include <cmath>

namespace hs {

namespace {

Iso3 to_iso(const KDL::Frame& f) {
  Iso3 out = Iso3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = f.M(r, c);
    out.translation()[r] = f.p[r];
  }
  return out;
}

Vec3 to_vec(const KDL::Vector& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

KinematicChain RobotModel::chain(std::string_view root, std::string_view tip) const {
  const int root_link = require_link(root);
  const int tip_link = require_link(tip);
  // tip must lie below root
  bool below = false;
  for (int l = tip_link; l >= 0;) {
    if (l == root_link) {
      below = true;
      break;
    }
    const int pj = links_[static_cast<std::size_t>(l)].parent_joint;
    l = pj < 0 ? -1 : joints_[static_cast<std::size_t>(pj)].parent_link;
  }
  if (!below) {
    throw InputError({source_}, "no chain from '" + std::string(root) + "' to '" + std::string(tip) +
                                    "': the tip is not below the root");
  }
  KDL::Chain kdl;
  if (!impl_->tree.getChain(std::string(root), std::string(tip), kdl))
    throw InputError({source_}, "KDL cannot build the chain " + std::string(root) + " -> " + std::string(tip));

  KinematicChain c;
  c.root_ = root;
  c.tip_ = tip;
  Iso3 pending = Iso3::Identity();  // fixed transform since the last moving joint
  for (unsigned s = 0; s < kdl.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = kdl.getSegment(s);
    const KDL::Joint& kj = seg.getJoint();
    const Iso3 f_tip = to_iso(seg.getFrameToTip());
    if (kj.getType() == KDL::Joint::None) {
      pending = pending * f_tip;
      continue;
    }
    const auto joint = joint_index(kj.getName());
    HS_ASSERT(joint.has_value(), "KDL joint missing from the model: " + kj.getName());
    const Joint& j = joints_[static_cast<std::size_t>(*joint)];
    // fold the fixed part into the previous segment (or the base)
    if (c.segments_.empty()) {
      c.base_ = pending;
    } else {
      auto& prev = c.segments_.back();
      const Iso3 after = Iso3(Eigen::Translation3d(prev.after_pos)) * Iso3(prev.after_rot) * pending;
      prev.after_rot = after.linear();
      prev.after_pos = after.translation();
    }
    pending = Iso3::Identity();

    KinematicChain::Segment out;
    out.pivot = to_vec(kj.JointOrigin());
    out.axis = to_vec(kj.JointAxis()).normalized();
    out.prismatic = j.type == JointType::kPrismatic;
    const Iso3 after = Iso3(Eigen::Translation3d(-out.pivot)) * f_tip;
    out.after_rot = after.linear();
    out.after_pos = after.translation();
    // variable: the joint itself or its mimic master
    const int master_joint = j.mimic ? j.mimic->master : *joint;
    if (j.mimic) {
      out.multiplier = j.mimic->multiplier;
      out.offset = j.mimic->offset;
    }
    const Joint& master = joints_[static_cast<std::size_t>(master_joint)];
    auto it = std::find(c.variable_names_.begin(), c.variable_names_.end(), master.name);
    if (it == c.variable_names_.end()) {
      c.variable_names_.push_back(master.name);
      c.model_variables_.push_back(master.variable);
      it = c.variable_names_.end() - 1;
    }
    out.variable = static_cast<int>(it - c.variable_names_.begin());
    c.segments_.push_back(out);
  }
  if (c.segments_.empty()) {
    c.base_ = pending;
  } else {
    auto& prev = c.segments_.back();
    const Iso3 after = Iso3(Eigen::Translation3d(prev.after_pos)) * Iso3(prev.after_rot) * pending;
    prev.after_rot = after.linear();
    prev.after_pos = after.translation();
  }
  c.finish_segments();
  const int n = c.dof();
  c.lower_.resize(n);
  c.upper_.resize(n);
  c.max_velocity_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto& l = variable_limits(c.model_variables_[static_cast<std::size_t>(i)]);
    c.lower_[i] = l.lower;
    c.upper_[i] = l.upper;
    c.max_velocity_[i] = l.velocity;
  }
  return c;
}

namespace {
// r <- r * Rot(axis unit_axis, angle), touching only the two columns that change
inline void rotate_about_unit_axis(Mat3& r, int unit_axis, double s, double c) {
  const int a = (unit_axis + 1) % 3, b = (unit_axis + 2) % 3;
  const Vec3 ca = r.col(a), cb = r.col(b);
  r.col(a) = c * ca + s * cb;
  r.col(b) = c * cb - s * ca;
}
}  // namespace

template <class OnJoint>
Iso3 KinematicChain::walk(const VecX& q, OnJoint&& on_joint) const {
  HS_ASSERT(q.size() == dof(), "chain joint vector of the wrong size");
  Mat3 r = base_.linear();
  Vec3 p = base_.translation();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const double value = s.multiplier * q[s.variable] + s.offset;
    p.noalias() += r * s.pivot;
    on_joint(i, p, r, s);
    if (s.prismatic) {
      p.noalias() += r * (s.axis * value);
    } else if (s.unit_axis >= 0) {
      rotate_about_unit_axis(r, s.unit_axis, s.unit_sign * std::sin(value), std::cos(value));
    } else {
      r = r * Eigen::AngleAxisd(value, s.axis).toRotationMatrix();
    }
    p.noalias() += r * s.after_pos;
    if (!s.after_identity) r = r * s.after_rot;
  }
  Iso3 out = Iso3::Identity();
  out.linear() = r;
  out.translation() = p;
  return out;
}

Iso3 KinematicChain::fk(const VecX& q) const {
  return walk(q, [](std::size_t, const Vec3&, const Mat3&, const Segment&) {});
}

void KinematicChain::fk_jacobian(const VecX& q, Iso3& tip, Mat6X& jacobian) const {
  // pivots and axes in the root frame, then the geometric Jacobian at the tip
  constexpr int kMax = 16;
  HS_ASSERT(segments_.size() <= kMax, "chain longer than 16 moving joints");
  Vec3 points[kMax], axes[kMax];
  tip = walk(q, [&](std::size_t i, const Vec3& p, const Mat3& r, const Segment& s) {
    points[i] = p;
    axes[i] = r * s.axis;
  });
  jacobian.setZero(6, dof());
  const Vec3 p = tip.translation();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (s.prismatic) {
      jacobian.block<3, 1>(0, s.variable) += s.multiplier * axes[i];
    } else {
      jacobian.block<3, 1>(0, s.variable) += s.multiplier * axes[i].cross(p - points[i]);
      jacobian.block<3, 1>(3, s.variable) += s.multiplier * axes[i];
    }
  }
}

void KinematicChain::finish_segments() {
  for (Segment& s : segments_) {
    s.unit_axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(s.axis[k]) - 1.0) < 1e-12) {
        s.unit_axis = k;
        s.unit_sign = s.axis[k] > 0 ? 1.0 : -1.0;
        s.axis = Vec3::Unit(k) * s.unit_sign;
      }
    }
    s.after_identity = s.after_rot.isIdentity(1e-12);
    if (s.after_identity) s.after_rot = Mat3::Identity();
  }
}

std::vector<Vec3> KinematicChain::axes(const VecX& q) const {
  std::vector<Vec3> out(static_cast<std::size_t>(dof()), Vec3::Zero());
  walk(q, [&](std::size_t, const Vec3&, const Mat3& r, const Segment& s) {
    auto& axis = out[static_cast<std::size_t>(s.variable)];
    if (axis.isZero()) axis = r * s.axis;
  });
  return out;
}

VecX KinematicChain::extract(const VecX& robot_q) const {
  VecX out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = robot_q[model_variables_[static_cast<std::size_t>(i)]];
  return out;
}

void KinematicChain::insert(const VecX& chain_q, VecX& robot_q) const {
  for (int i = 0; i < dof(); ++i) robot_q[model_variables_[static_cast<std::size_t>(i)]] = chain_q[i];
}

bool KinematicChain::within_limits(const VecX& q, double tolerance) const {
  for (int i = 0; i < dof(); ++i)
    if (q[i] < lower_[i] - tolerance || q[i] > upper_[i] + tolerance) return false;
  return true;
}

ChainMirror::ChainMirror(const KinematicChain& a, const KinematicChain& b) {
  const std::string what = "chains " + a.root() + "->" + a.tip() + " and " + b.root() + "->" + b.tip();
  if (a.dof() != b.dof()) throw InputError({what}, "not mirror images: different numbers of joints");
  const VecX zero = VecX::Zero(a.dof());
  const auto axes_a = a.axes(zero);
  const auto axes_b = b.axes(zero);
  const Mat3 m = mirror_y();
  signs_.resize(a.dof());
  // M R(n, t) M = R(-M n, t): equal angles when b's axis is -M times a's, opposite when +M
  for (int i = 0; i < a.dof(); ++i) {
    const double d = axes_b[static_cast<std::size_t>(i)].dot(m * axes_a[static_cast<std::size_t>(i)]);
    if (std::abs(std::abs(d) - 1.0) > 1e-6)
      throw InputError({what}, "not mirror images: axes of joint " + std::to_string(i) + " differ");
    signs_[i] = d < 0 ? 1.0 : -1.0;
  }
  // check poses at a few configurations
  for (int k = 0; k < 4; ++k) {
    VecX q(a.dof());
    for (int i = 0; i < a.dof(); ++i) q[i] = 0.3 * std::sin(1.7 * i + 0.9 * k + 0.4);
    const Iso3 pa = mirror_pose(a.fk(q));
    const Iso3 pb = b.fk(map(q));
    if ((pa.linear() - pb.linear()).norm() > 1e-6 || (pa.translation() - pb.translation()).norm() > 1e-6)
      throw InputError({what}, "not mirror images: mirrored joint values give different poses");
  }
}

}  // namespace hs

#include "hs/model/kdl_reference.hpp"

namespace hs {

KDL::Chain kdl_chain(const RobotModel& model, std::string_view root, std::string_view tip) {
  KDL::Chain out;
  if (!model.impl().tree.getChain(std::string(root), std::string(tip), out))
    throw InputError({model.source()}, "KDL has no chain " + std::string(root) + " -> " + std::string(tip));
  return out;
}

}  // namespace hs

namespace hs {

std::optional<int> hand_variable(const RobotModel& model, const FrameNames& frames, Side side, std::vector<int>* all) {
  const int hf = model.require_link(handover_frame(frames, side));
  const int joint = model.links()[static_cast<std::size_t>(hf)].parent_joint;
  if (joint < 0) return std::nullopt;
  const int mount = model.joints()[static_cast<std::size_t>(joint)].parent_link;
  const auto vars = model.subtree_variables(mount, false);
  if (all) *all = vars;
  if (vars.empty()) return std::nullopt;
  return vars.front();
}

std::optional<ChainEnds> named_chain(const FrameNames& frames, std::string_view name) {
  if (name == "right_arm") return ChainEnds{frames.torso_upper, frames.handover_right};
  if (name == "left_arm") return ChainEnds{frames.torso_upper, frames.handover_left};
  if (name == "head") return ChainEnds{frames.torso_upper, frames.gaze};
  return std::nullopt;
}

}  // namespace hs
