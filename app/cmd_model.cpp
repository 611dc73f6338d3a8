#include "commands.hpp"

#include "hs/model/chain.hpp"
#include "hs/model/collision.hpp"
#include "hs/model/robot_model.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

namespace hs::app {

namespace {

RobotModel load(const Context& ctx, const ModelArgs& args) {
  const auto path = args.urdf ? *args.urdf : ctx.resolve(ctx.params.model.urdf);
  std::vector<std::string> warnings;
  RobotModel model = RobotModel::load_file(path, &warnings);
  for (const auto& w : warnings) spdlog::warn("{}", w);
  return model;
}

std::string limits_text(const Joint& j) {
  char buf[160];
  if (j.type == JointType::kRevolute) {
    std::snprintf(buf, sizeof buf, "[%8.2f, %8.2f] deg  %7.2f deg/s  %6.1f Nm", rad_to_deg(j.limits.lower),
                  rad_to_deg(j.limits.upper), rad_to_deg(j.limits.velocity), j.limits.effort);
  } else if (j.type == JointType::kPrismatic) {
    std::snprintf(buf, sizeof buf, "[%8.3f, %8.3f] m    %7.3f m/s    %6.1f N", j.limits.lower, j.limits.upper,
                  j.limits.velocity, j.limits.effort);
  } else if (j.type == JointType::kContinuous) {
    std::snprintf(buf, sizeof buf, "continuous          %7.2f deg/s", rad_to_deg(j.limits.velocity));
  } else {
    buf[0] = '\0';
  }
  return buf;
}

std::optional<ChainEnds> resolve_chain(const Context& ctx, const std::string& name) {
  if (auto c = named_chain(ctx.params.model.frames, name)) return c;
  const auto colon = name.find(':');
  if (colon == std::string::npos) return std::nullopt;
  return ChainEnds{name.substr(0, colon), name.substr(colon + 1)};
}

}  // namespace

int model_info(const Context& ctx, const ModelArgs& args) {
  const RobotModel model = load(ctx, args);
  std::printf("robot '%s' from %s\n", model.name().c_str(), model.source().c_str());
  std::printf("%zu links, %zu joints, %d actuated joints\n\n", model.links().size(), model.joints().size(),
              model.num_variables());
  std::printf("LINKS (parent joint; visuals / collision shapes)\n");
  for (const auto& l : model.links()) {
    std::size_t stand_ins = 0;
    for (const auto& s : l.visuals) stand_ins += s.stand_in;
    std::printf("  %-28s %-26s %zu / %zu%s\n", l.name.c_str(),
                l.parent_joint < 0 ? "(root)" : model.joints()[static_cast<std::size_t>(l.parent_joint)].name.c_str(),
                l.visuals.size(), l.collisions.size(), stand_ins ? "  (mesh missing: stand-in)" : "");
  }
  std::printf("\nJOINTS (type; parent -> child; axis; limits)\n");
  for (const auto& j : model.joints()) {
    std::string mimic;
    if (j.mimic)
      mimic = "  mimics " + model.joints()[static_cast<std::size_t>(j.mimic->master)].name + " x" +
              std::to_string(j.mimic->multiplier).substr(0, 4);
    std::printf("  %-26s %-10s %-18s -> %-22s axis (%5.2f %5.2f %5.2f)  %s%s\n", j.name.c_str(),
                std::string(to_string(j.type)).c_str(), model.links()[static_cast<std::size_t>(j.parent_link)].name.c_str(),
                model.links()[static_cast<std::size_t>(j.child_link)].name.c_str(), j.axis.x(), j.axis.y(), j.axis.z(),
                limits_text(j).c_str(), mimic.c_str());
  }
  std::printf("\nCHAINS\n");
  for (auto name : kChainNames) {
    const auto ends = named_chain(ctx.params.model.frames, name);
    if (!model.link_index(ends->root) || !model.link_index(ends->tip)) {
      std::printf("  %-10s %s -> %s: not in this model\n", std::string(name).c_str(), ends->root.c_str(), ends->tip.c_str());
      continue;
    }
    const KinematicChain c = model.chain(ends->root, ends->tip);
    const Iso3 zero = c.fk(VecX::Zero(c.dof()));
    std::printf("  %-10s %s -> %s, %d joints:", std::string(name).c_str(), c.root().c_str(), c.tip().c_str(), c.dof());
    for (const auto& v : c.variable_names()) std::printf(" %s", v.c_str());
    std::printf("\n             tip at zero: (%.4f, %.4f, %.4f) m\n", zero.translation().x(), zero.translation().y(),
                zero.translation().z());
  }
  const SelfCollisionChecker checker(model, ctx.params.model.collision);
  std::printf("\nSELF-COLLISION: %zu link pairs checked", checker.num_checked_pairs());
  if (!checker.disabled_at_zero().empty()) {
    std::printf("; %zu touch at the zero pose and are skipped:", checker.disabled_at_zero().size());
    for (const auto& [a, b] : checker.disabled_at_zero()) std::printf(" %s:%s", a.c_str(), b.c_str());
  }
  std::printf("\nzero pose in collision: %s\n", checker.in_collision(model.zero_state()) ? "yes" : "no");
  return kOk;
}

int model_fk(const Context& ctx, const ModelArgs& args, const std::string& chain_name, const std::string& q_list,
             bool degrees) {
  const RobotModel model = load(ctx, args);
  const auto ends = resolve_chain(ctx, chain_name);
  if (!ends) {
    std::fprintf(stderr, "--chain: unknown chain '%s' (expected right_arm, left_arm, head or ROOT:TIP)\n",
                 chain_name.c_str());
    return kBadInput;
  }
  const KinematicChain chain = model.chain(ends->root, ends->tip);
  VecX q = VecX::Zero(chain.dof());
  if (!q_list.empty()) {
    const std::vector<double> values =
        parse_number_list(q_list, "--q", std::to_string(chain.dof()) + " comma-separated joint values");
    if (static_cast<int>(values.size()) != chain.dof()) {
      std::fprintf(stderr, "--q: %zu values given, chain %s -> %s has %d joints (", values.size(),
                   chain.root().c_str(), chain.tip().c_str(), chain.dof());
      for (std::size_t i = 0; i < chain.variable_names().size(); ++i)
        std::fprintf(stderr, "%s%s", i ? ", " : "", chain.variable_names()[i].c_str());
      std::fprintf(stderr, ")\n");
      return kBadInput;
    }
    for (int i = 0; i < chain.dof(); ++i) q[i] = degrees ? deg_to_rad(values[static_cast<std::size_t>(i)]) : values[static_cast<std::size_t>(i)];
  }
  if (!chain.within_limits(q)) std::fprintf(stderr, "warning: joint values outside the joint limits\n");
  const Iso3 tip = chain.fk(q);
  const Vec3 rpy = matrix_to_rpy(tip.linear());
  const Quat quat(tip.linear());
  std::printf("chain %s -> %s\n", chain.root().c_str(), chain.tip().c_str());
  std::printf("position   %.6f %.6f %.6f m\n", tip.translation().x(), tip.translation().y(), tip.translation().z());
  std::printf("rpy        %.6f %.6f %.6f rad\n", rpy.x(), rpy.y(), rpy.z());
  std::printf("quaternion %.6f %.6f %.6f %.6f (x y z w)\n", quat.x(), quat.y(), quat.z(), quat.w());
  return kOk;
}

}  // namespace hs::app
