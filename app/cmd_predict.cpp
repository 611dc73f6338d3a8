// predict: the OTP predictor offline on motion-capture data (e.g. a human-human dataset).
#include "commands.hpp"

#include "hs/common/error.hpp"
#include "hs/io/csv.hpp"
#include "hs/prediction/otp.hpp"

#include <cstdio>
#include <fstream>

namespace hs::app {

const char* kPredictFormat = R"(Input CSV (header row, then one row per sample; metres, z up, seconds, any fixed world frame,
rows at any rate, time strictly increasing):
  t,hand_x,hand_y,hand_z                       required
  wrist_x,wrist_y,wrist_z,torso_x,torso_y,torso_z   optional (fields may be empty); give the static OTP
                                                     its arm and body (eq 8.2), the torso also the walking
                                                     velocity the reach onset is judged against
  body_x,body_y                                      optional: where the person stands (a pelvis marker,
                                                     a person track), which a lean does not move; the
                                                     static OTP's distance and the walking velocity
                                                     then come from it (prediction.otp.distance_from)
The receiver (robot) stands at --robot-pose x,y,z,yaw (its torso's foot point, facing along yaw).
Output CSV, one row per input row:
  t,stage,static_x,static_y,static_z,dynamic_x,dynamic_y,dynamic_z,integrated_x,integrated_y,integrated_z,t_end
stage is none|fixed|blended|locked; fields are empty before a prediction exists. The reach onset is
detected from the hand itself.)";

int predict(const Context& ctx, const PredictArgs& args) {
  // the receiver
  const std::vector<double> pose = parse_number_list(args.robot_pose, "--robot-pose", "x,y,z,yaw");
  if (pose.size() != 4) throw InputError({"--robot-pose"}, "expected four numbers x,y,z,yaw");
  const std::vector<std::string> body = {"wrist_x", "wrist_y", "wrist_z", "torso_x", "torso_y", "torso_z",
                                         "body_x",  "body_y"};
  const CsvTable table = read_csv(args.hands, {"t", "hand_x", "hand_y", "hand_z"}, body);
  const int it = table.column("t"), ihx = table.column("hand_x");
  const int iwx = table.column("wrist_x"), itx = table.column("torso_x"), ibx = table.column("body_x");
  const bool has_wrist = iwx >= 0 && table.column("wrist_y") >= 0 && table.column("wrist_z") >= 0;
  const bool has_torso = itx >= 0 && table.column("torso_y") >= 0 && table.column("torso_z") >= 0;
  const bool has_body = ibx >= 0 && table.column("body_y") >= 0;
  for (std::size_t r = 1; r < table.rows.size(); ++r)
    if (table.rows[r][static_cast<std::size_t>(it)] <= table.rows[r - 1][static_cast<std::size_t>(it)])
      throw InputError({table.source, table.lines[r]}, "time does not increase (t = " +
                                                           csv_number(table.rows[r][static_cast<std::size_t>(it)]) +
                                                           " after " + csv_number(table.rows[r - 1][static_cast<std::size_t>(it)]) + ")");

  OtpParams params = ctx.params.prediction.otp;
  if (!args.method.empty()) {
    bool found = false;
    for (int m = 0; m < 3; ++m)
      if (kOtpMethodNames[m] == args.method) {
        params.method = static_cast<OtpMethod>(m);
        found = true;
      }
    if (!found) throw InputError({"--method"}, "expected integrated, current_hand or constant_velocity");
  }
  auto predictor = make_otp_predictor(params);
  predictor->set_receiver({Vec3(pose[0], pose[1], pose[2]), pose[3]});

  std::ofstream out(args.out);
  if (!out) throw InputError({args.out.string()}, "cannot write");
  out << "t,stage,static_x,static_y,static_z,dynamic_x,dynamic_y,dynamic_z,integrated_x,integrated_y,integrated_z,t_end\n";
  std::optional<Vec3> wrist, torso;
  WalkingVelocity walking(params.body_velocity_window, params.body_min_speed);  // from the body, or the torso
  Vec3 body_velocity = Vec3::Zero();
  long predicted = 0;
  std::optional<Seconds> onset;
  const auto vec = [](const std::vector<double>& row, int i) {
    return Vec3(row[static_cast<std::size_t>(i)], row[static_cast<std::size_t>(i + 1)], row[static_cast<std::size_t>(i + 2)]);
  };
  for (const auto& row : table.rows) {
    const double t = row[static_cast<std::size_t>(it)];
    if (has_wrist) {
      const Vec3 w = vec(row, iwx);
      if (w.allFinite()) wrist = w;
    }
    if (has_torso) {
      const Vec3 tor = vec(row, itx);
      if (tor.allFinite()) {
        if (!has_body) walking.add(t, tor);
        torso = tor;
      }
    }
    if (has_body) {
      const Vec3 b(row[static_cast<std::size_t>(ibx)], row[static_cast<std::size_t>(ibx + 1)], 0.0);
      if (b.allFinite()) walking.add(t, b);
      if (const auto at = walking.position(); at && b.allFinite()) predictor->set_floor_position(t, *at);
    }
    body_velocity = walking.velocity();
    predictor->set_body(t, wrist, torso);
    predictor->set_body_velocity(body_velocity);
    const OtpPrediction p = predictor->update(t, vec(row, ihx));
    if (p.onset_time && !onset) onset = p.onset_time;
    const auto put = [&](const std::optional<Vec3>& v) {
      for (int k = 0; k < 3; ++k) out << ',' << (v ? csv_number((*v)[k]) : std::string());
    };
    out << csv_number(t) << ',' << kOtpStageNames[static_cast<int>(p.stage)];
    put(p.static_otp);
    put(p.dynamic_otp);
    put(p.integrated_otp);
    out << ',' << (p.t_end ? csv_number(*p.t_end) : std::string()) << '\n';
    predicted += p.integrated_otp.has_value();
  }
  std::printf("predict (%s): %zu rows from %s, reach onset %s, %ld rows with a prediction -> %s\n",
              predictor->name().c_str(), table.rows.size(), args.hands.string().c_str(),
              onset ? (std::to_string(*onset) + " s").c_str() : "not found", predicted, args.out.string().c_str());
  return kOk;
}

}  // namespace hs::app
