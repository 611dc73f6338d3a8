#include "hs/sim/jtc.hpp"

#include "hs/common/error.hpp"

#include <cmath>

namespace hs {

JointTrajectoryController::JointTrajectoryController(VecX initial_position) : hold_(std::move(initial_position)) {}

void JointTrajectoryController::replace(Seconds now, const std::vector<TrajectoryPoint>& points) {
  if (points.empty()) return;
  if (!segments_.empty() && now > end_time() && now - end_time() < 0.5) ++starved_;
  const JtcSample current = sample(now);
  const int n = size();
  const std::size_t m = points.size();
  // fill in missing velocities
  std::vector<VecX> vel(m, VecX::Zero(n));
  std::vector<VecX> pos(m);
  std::vector<Seconds> times(m);
  for (std::size_t i = 0; i < m; ++i) {
    HS_ASSERT(points[i].positions.size() == n, "trajectory point of the wrong size");
    pos[i] = points[i].positions;
    times[i] = now + points[i].time_from_start;
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (points[i].velocities.size() == n) {
      vel[i] = points[i].velocities;
      continue;
    }
    if (i + 1 == m) continue;  // last point: stop there
    const VecX& prev_p = i == 0 ? current.position : pos[i - 1];
    const Seconds prev_t = i == 0 ? now : times[i - 1];
    const double d0 = std::max(1e-6, times[i] - prev_t);
    const double d1 = std::max(1e-6, times[i + 1] - times[i]);
    const VecX s0 = (pos[i] - prev_p) / d0;
    const VecX s1 = (pos[i + 1] - pos[i]) / d1;
    for (int j = 0; j < n; ++j) vel[i][j] = s0[j] * s1[j] <= 0 ? 0.0 : 0.5 * (s0[j] + s1[j]);
  }
  segments_.clear();
  Seconds t0 = now;
  VecX p0 = current.position, v0 = current.velocity;
  for (std::size_t i = 0; i < m; ++i) {
    const Seconds t1 = std::max(times[i], t0 + 1e-6);
    segments_.push_back({t0, t1, p0, v0, pos[i], vel[i]});
    t0 = t1;
    p0 = pos[i];
    v0 = vel[i];
  }
  hold_ = pos.back();
}

void JointTrajectoryController::hold(Seconds, const VecX& position) {
  segments_.clear();
  hold_ = position;
}

JtcSample JointTrajectoryController::sample(Seconds t) const {
  const int n = size();
  if (segments_.empty() || t >= segments_.back().t1) return {hold_, VecX::Zero(n), VecX::Zero(n)};
  const Segment* s = &segments_.front();
  for (const auto& seg : segments_) {
    if (t < seg.t1) {
      s = &seg;
      break;
    }
  }
  const double h = s->t1 - s->t0;
  const double u = std::clamp((t - s->t0) / h, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u;
  // cubic Hermite basis and derivatives (with respect to u)
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  const double a00 = 12 * u - 6, a10 = 6 * u - 4, a01 = -12 * u + 6, a11 = 6 * u - 2;
  JtcSample out;
  out.position = h00 * s->p0 + h10 * h * s->v0 + h01 * s->p1 + h11 * h * s->v1;
  out.velocity = (d00 * s->p0 + d10 * h * s->v0 + d01 * s->p1 + d11 * h * s->v1) / h;
  out.acceleration = (a00 * s->p0 + a10 * h * s->v0 + a01 * s->p1 + a11 * h * s->v1) / (h * h);
  return out;
}

}  // namespace hs
