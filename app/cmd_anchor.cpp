// anchor: the robot's world frame in a headset's world frame (docs/mr_protocol.md, Anchoring).
//   detect  measures it from a headset camera image of the marker on the robot and stores it
//   check   measures the error of a stored anchor against a new view (exit 1 beyond the tolerance)
//   show    prints a stored anchor and the retained message `serve` publishes for it
//   set     stores one entered by hand
#include "commands.hpp"

#include "hs/common/error.hpp"
#include "hs/common/math.hpp"
#include "hs/mr/anchor.hpp"

#include <cmath>
#include <cstdio>

namespace hs::app {

namespace {

Vec3 vec3_of(const std::string& text, const std::string& option) {
  const auto v = parse_number_list(text, option, "x,y,z");
  if (v.size() != 3) throw InputError({option}, "'" + text + "': expected 3 numbers x,y,z");
  return {v[0], v[1], v[2]};
}

/// x,y,z,qx,qy,qz,qw (the protocol's order) as a pose.
Iso3 pose_of(const std::string& text, const std::string& option) {
  const auto v = parse_number_list(text, option, "x,y,z,qx,qy,qz,qw");
  if (v.size() != 7) throw InputError({option}, "'" + text + "': expected 7 numbers x,y,z,qx,qy,qz,qw");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (std::abs(q.norm() - 1.0) > 0.02) throw InputError({option}, "'" + text + "': the quaternion is not of norm 1");
  Iso3 out = Iso3::Identity();
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = Vec3(v[0], v[1], v[2]);
  return out;
}

/// The marker's pose in the robot's world frame at the given joint values and base pose.
Iso3 marker_world(const Context& ctx, const AnchorArgs& args, const mr::MarkerSpec& marker) {
  const RobotModel model = load_robot(ctx);
  VecX q = model.zero_state();
  if (!args.q.empty()) {
    const auto v = parse_number_list(args.q, "--q", "joint values in the order of `model info`");
    q = Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  const auto b = parse_number_list(args.base, "--base", "x,y,z,yaw");
  if (b.size() != 4) throw InputError({"--base"}, "'" + args.base + "': expected 4 numbers x,y,z,yaw");
  return mr::marker_in_world(model, q, make_pose({b[0], b[1], b[2]}, {0, 0, b[3]}), marker);
}

/// A configuration file: as given when it exists there, else relative to the asset root.
std::filesystem::path config_file(const Context& ctx, const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec) ? p : ctx.resolve(p);
}

void print_anchor(const mr::StoredAnchor& s) {
  const Eigen::Quaterniond q(mr::to_anchor(s).world_in_headset.linear());
  std::printf("source       %s\n", std::string(mr::kAnchorSourceNames[static_cast<int>(s.source)]).c_str());
  std::printf("position     [%.4f, %.4f, %.4f] m (the robot's world origin in the headset frame)\n", s.position.x(),
              s.position.y(), s.position.z());
  std::printf("rpy          [%.5f, %.5f, %.5f] rad = [%.2f, %.2f, %.2f] deg\n", s.rpy.x(), s.rpy.y(), s.rpy.z(),
              rad_to_deg(s.rpy.x()), rad_to_deg(s.rpy.y()), rad_to_deg(s.rpy.z()));
  std::printf("quaternion   [%.5f, %.5f, %.5f, %.5f] (x, y, z, w)\n", q.x(), q.y(), q.z(), q.w());
  if (s.residual >= 0) std::printf("residual     %.2f mm at the marker (%.3f px RMS, %.3f m away)\n", 1000 * s.residual,
                                   s.reprojection_px, s.distance);
  if (!s.marker.empty()) std::printf("marker       %s\n", s.marker.c_str());
  if (!s.image.empty()) std::printf("image        %s\n", s.image.c_str());
  if (!s.measured.empty()) std::printf("measured     %s\n", s.measured.c_str());
}

std::string describe(const mr::MarkerSpec& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s #%d, %.3f m, on %s at [%.4f, %.4f, %.4f] rpy [%.4f, %.4f, %.4f]",
                m.dictionary.c_str(), m.id, m.size, m.link.c_str(), m.position.x(), m.position.y(), m.position.z(),
                m.rpy.x(), m.rpy.y(), m.rpy.z());
  return buf;
}

}  // namespace

int anchor(const Context& ctx, const AnchorArgs& args) {
  if (args.action == "show") {
    const auto& file = args.anchor;
    const mr::StoredAnchor s = mr::load_anchor_file(file);
    std::printf("anchor %s\n", file.string().c_str());
    print_anchor(s);
    std::printf("retained message: %s\n", mr::encode_anchor(mr::to_anchor(s), mr::wall_now()).c_str());
    return kOk;
  }
  if (args.action == "set") {
    mr::Anchor a;
    a.source = mr::Anchor::Source::kManual;
    a.world_in_headset = make_pose(vec3_of(args.position, "--position"), vec3_of(args.rpy, "--rpy"));
    mr::StoredAnchor s = mr::to_stored(a);
    mr::save_anchor_file(args.out, s);
    std::printf("anchor set by hand, written to %s\n", args.out.string().c_str());
    print_anchor(s);
    return kOk;
  }
  const mr::CameraIntrinsics camera = mr::load_camera_intrinsics(config_file(ctx, args.camera));
  const mr::MarkerSpec marker = mr::load_marker_spec(config_file(ctx, args.marker));
  const Iso3 camera_pose = pose_of(args.camera_pose, "--camera-pose");
  const Iso3 world_marker = marker_world(ctx, args, marker);
  if (args.action == "detect") {
    const mr::MarkerAnchor m = mr::anchor_from_marker(args.image, camera, camera_pose, marker, world_marker);
    mr::StoredAnchor s = mr::to_stored(m.anchor);
    s.reprojection_px = m.view.reprojection_px;
    s.distance = m.view.distance;
    s.image = std::filesystem::absolute(args.image).string();
    s.marker = describe(marker);
    mr::save_anchor_file(args.out, s);
    std::printf("anchor measured from %s, written to %s\n", args.image.string().c_str(), args.out.string().c_str());
    print_anchor(s);
    return kOk;
  }
  if (args.action == "check") {
    const auto& file = args.anchor;
    const mr::Anchor stored = mr::to_anchor(mr::load_anchor_file(file));
    const mr::AnchorCheck c = mr::check_anchor(stored, args.image, camera, camera_pose, marker, world_marker);
    const bool ok = c.position_error <= args.tolerance && c.angle_error <= deg_to_rad(args.tolerance_deg);
    std::printf("anchor %s against %s: the marker is %.1f mm and %.2f deg from where the anchor puts it "
                "(%.1f px RMS in the image; the view itself %.2f px, %.3f m away): %s (tolerance %.1f mm, %.2f deg)\n",
                file.string().c_str(), args.image.string().c_str(), 1000 * c.position_error, rad_to_deg(c.angle_error),
                c.reprojection_px, c.view.reprojection_px, c.view.distance, ok ? "OK" : "MOVED, measure it again",
                1000 * args.tolerance, args.tolerance_deg);
    return ok ? kOk : kFailed;
  }
  throw InputError({"anchor"}, "unknown action '" + args.action + "' (detect, check, show, set)");
}

}  // namespace hs::app
