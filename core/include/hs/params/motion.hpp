// Parameters of the reaching motion (core/motion, HANDOVER.md §7, thesis chapter 7).
#pragma once

#include "hs/params/field.hpp"

namespace hs {

struct BaseTrajectoryParams {
  std::string directory = "assets/trajectories";  // base-trajectory files (*.bt); relative to the asset root
  Vec3 p_offset{-0.05, 0.0, 0.0};  // [m] eq 7.1: approach offset added to the goal (arm root frame)
  // goal validation: damped-least-squares position IK from the selected BT's end
  int ik_iterations = 200;
  double ik_damping = 0.05;        // [m] lambda of the validation IK
  double ik_tolerance = 0.01;      // [m] a goal is reachable when the IK gets this close

  template <class S, class V>
  static void fields(S& s, V& v) {
    v(s.directory, {.name = "directory", .doc = "base-trajectory files (*.bt), relative to the asset root"});
    v(s.p_offset, {.name = "p_offset", .unit = "m", .min = -1, .max = 1, .live = true,
                   .doc = "approach offset added to the goal for the BT selection (eq 7.1), arm root frame"});
    v(s.ik_iterations, {.name = "ik_iterations", .min = 1, .max = 10000, .live = true,
                        .doc = "iterations of the goal-validation IK"});
    v(s.ik_damping, {.name = "ik_damping", .unit = "m", .min = 1e-4, .max = 1, .live = true,
                     .doc = "damping of the goal-validation IK"});
    v(s.ik_tolerance, {.name = "ik_tolerance", .unit = "m", .min = 1e-4, .max = 0.2, .live = true,
                       .doc = "a goal the IK gets this close to is reachable"});
  }
};

struct MotionParams {
  BaseTrajectoryParams bt;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("bt", s.bt);
  }
};

}  // namespace hs
