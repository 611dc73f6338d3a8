// KDL's own view of a model's chains: the reference our FK, Jacobians and IK steps are tested and
// benchmarked against.
#pragma once

#include "hs/model/robot_model.hpp"

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <string_view>

namespace hs {

/// The KDL chain kdl_parser builds for root -> tip (throws InputError when there is none).
KDL::Chain kdl_chain(const RobotModel& model, std::string_view root, std::string_view tip);

inline KDL::JntArray to_kdl(const VecX& q) {
  KDL::JntArray out(static_cast<unsigned>(q.size()));
  out.data = q;
  return out;
}

inline Iso3 from_kdl(const KDL::Frame& f) {
  Iso3 out = Iso3::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = f.M(r, c);
    out.translation()[r] = f.p[r];
  }
  return out;
}

}  // namespace hs
