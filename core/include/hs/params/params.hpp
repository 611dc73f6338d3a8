// All parameters of handover-studio: one struct per module, gathered here. Defaults come from
// HANDOVER.md. Parameters are not state: they change only between ticks, with a revision number.
#pragma once

#include "hs/params/behavior.hpp"
#include "hs/params/gaze.hpp"
#include "hs/params/gesture.hpp"
#include "hs/params/model.hpp"
#include "hs/params/motion.hpp"
#include "hs/params/perception.hpp"
#include "hs/params/prediction.hpp"
#include "hs/params/ros.hpp"
#include "hs/params/sim.hpp"
#include "hs/params/transfer.hpp"

namespace hs {

struct Params {
  ModelParams model;
  ObjectParams object;
  SimParams sim;
  PerceptionParams perception;
  PredictionParams prediction;
  MotionParams motion;
  TransferParams transfer;
  GazeParams gaze;
  GestureParams gesture;
  BehaviorParams behavior;
  RosParams ros;

  template <class S, class V>
  static void fields(S& s, V& v) {
    v.group("model", s.model);
    v.group("object", s.object);
    v.group("sim", s.sim);
    v.group("perception", s.perception);
    v.group("prediction", s.prediction);
    v.group("motion", s.motion);
    v.group("transfer", s.transfer);
    v.group("gaze", s.gaze);
    v.group("gesture", s.gesture);
    v.group("behavior", s.behavior);
    v.group("ros", s.ros);
  }
};

}  // namespace hs
