// The executable as a user runs it: exit status 0 done / 1 failed own checks / 2 bad input, and the
// messages that tell what went wrong.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Outcome {
  int status = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& args) {
  const std::string cmd = std::string(HS_EXE) + " " + args + " 2>&1";
  Outcome r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

const std::string kData = HS_TEST_DATA;

TEST(Cli, HelpListsTheSubcommands) {
  const Outcome r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* sub : {"params", "model", "sim", "bench"}) EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
}

TEST(Cli, BadArgumentsExitTwoWithAUsageLine) {
  for (const char* args : {"no-such-command", "params", "model fk --chain", "params list --bogus", "--frobnicate"}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("usage: handover-studio"), std::string::npos) << args << "\n" << r.output;
  }
}

// bag info on a bag python3 rosbag wrote: the table, and the JSON; a file that is no bag: exit 2
TEST(Cli, BagInfo) {
  char tmpl[] = "/tmp/hs_cli_bag_XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  const std::string bag = dir + "/b.bag";
  const std::string write = "/usr/bin/python3 -c \"import rosbag, rospy; from sensor_msgs.msg import JointState\n"
                            "with rosbag.Bag('" + bag + "', 'w') as b:\n"
                            "    [b.write('/joint_states', JointState(), rospy.Time.from_sec(1 + i * 0.1)) for i in range(11)]\"";
  ASSERT_EQ(std::system(write.c_str()), 0) << write;
  Outcome r = run("bag info " + bag);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 topics, 11 messages, 1.00 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sensor_msgs/JointState"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("10.0 Hz"), std::string::npos) << r.output;
  r = run("bag info --json " + bag);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["messages"], 11);
  EXPECT_EQ(j["topics"][0]["topic"], "/joint_states");
  r = run("bag info " + kData + "/params_good.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a ROS 1 bag"), std::string::npos) << r.output;
  std::system(("rm -rf " + dir).c_str());
}

// record a short scenario, rerun it (the recorded parameters reproduce it; other ones differ),
// annotate it, render it at a time; bad input exits 2 naming what is wrong
TEST(Cli, RecordRerunAnnotateSnapshot) {
  char tmpl[] = "/tmp/hs_cli_rec_XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  const std::string bag = dir + "/t.bag";
  Outcome r = run("record --scenario config/scenarios/task01_random_give.yaml --duration 12 --seed 3 --out " + bag);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("depth clouds"), std::string::npos) << r.output;
  r = run("bag info --json " + bag);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto info = nlohmann::json::parse(r.output);
  EXPECT_NEAR(info["duration_s"].get<double>(), 12.0, 0.02);

  r = run("rerun " + bag + " --out " + dir + "/same");
  EXPECT_EQ(r.status, 0) << r.output;
  auto summary = nlohmann::json::parse(std::ifstream(dir + "/same/summary.json"));
  EXPECT_TRUE(summary["decisions_identical"].get<bool>()) << r.output;
  EXPECT_EQ(summary["handovers"], summary["same"]);
  EXPECT_GE(summary["handovers"].get<int>(), 1) << r.output;

  // 15 more tracker messages (0.5 s at 30 Hz) before the visual trigger fires
  std::ofstream(dir + "/late.yaml") << "transfer:\n  visual:\n    consecutive: 35\n";
  r = run("rerun " + bag + " --with " + dir + "/late.yaml --out " + dir + "/late");
  EXPECT_EQ(r.status, 0) << r.output;
  summary = nlohmann::json::parse(std::ifstream(dir + "/late/summary.json"));
  EXPECT_GE(summary["different"].get<int>(), 1) << r.output;
  for (const char* f : {"handovers.json", "report.md", "recorded.csv", "rerun.csv", "phases.png"})
    EXPECT_TRUE(std::ifstream(dir + "/late/" + f).good()) << f;

  r = run("annotate " + bag + " --out " + dir + "/a.csv");
  EXPECT_EQ(r.status, 0) << r.output;
  std::ifstream csv(dir + "/a.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(header.rfind("handover,outcome,", 0), 0u) << header;
  EXPECT_EQ(row.rfind("1,", 0), 0u) << row;

  r = run("snapshot --recording " + bag + " --time 6 --size 320x240 --out " + dir + "/s.png");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("t = 6.00 s"), std::string::npos) << r.output;
  r = run("snapshot --recording " + bag + " --time 60 --out " + dir + "/s.png");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("outside the recording"), std::string::npos) << r.output;

  r = run("rerun " + kData + "/params_good.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a ROS 1 bag"), std::string::npos) << r.output;
  std::ofstream(dir + "/bad.yaml") << "transfer:\n  visual:\n    distance: -3\n";
  r = run("rerun " + bag + " --with " + dir + "/bad.yaml --out " + dir + "/bad");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:3"), std::string::npos) << r.output;
  r = run("record --compression zip --out " + dir + "/x.bag");
  EXPECT_EQ(r.status, 2) << r.output;
  std::system(("rm -rf " + dir).c_str());
}

TEST(Cli, ParamsListShowsTheRegistry) {
  const Outcome r = run("params list");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("model.collision.padding"), std::string::npos);
  EXPECT_NE(r.output.find("object.mass"), std::string::npos);
}

TEST(Cli, ParametersPageIsCurrent) {
  const Outcome r = run("params list --markdown");
  ASSERT_EQ(r.status, 0);
  std::FILE* f = std::fopen(HS_SOURCE_DIR "/docs/parameters.md", "r");
  ASSERT_NE(f, nullptr);
  std::string page;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), f)) page += buf.data();
  std::fclose(f);
  EXPECT_NE(page.find(r.output), std::string::npos)
      << "docs/parameters.md is stale: regenerate it with scripts/gen_param_docs.sh";
}

TEST(Cli, ParamsShowMarksChangedValues) {
  const Outcome r = run("--params " + kData + "/params_good.yaml params show --changed");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("*object.mass"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("object.radius"), std::string::npos) << r.output;
}

TEST(Cli, ParamsCheck) {
  const Outcome good = run("params check " + kData + "/params_good.yaml");
  EXPECT_EQ(good.status, 0) << good.output;
  EXPECT_NE(good.output.find("ok (2 of"), std::string::npos) << good.output;

  const Outcome bad = run("params check " + kData + "/params_bad.yaml");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("params_bad.yaml:2:9: object.mass out of range"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("params_bad.yaml:3:3: unknown parameter 'object.raduis'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("params_bad.yaml:6:14: model.collision.padding: expected a number"), std::string::npos)
      << bad.output;
  EXPECT_NE(bad.output.find("3 problems"), std::string::npos) << bad.output;

  EXPECT_EQ(run("params check /nonexistent.yaml").status, 2);
  // a bad --params file stops any command before it starts
  const Outcome any = run("--params " + kData + "/params_bad.yaml params show");
  EXPECT_EQ(any.status, 2);
}

TEST(Cli, ModelInfoAndFk) {
  const Outcome info = run("model info");
  EXPECT_EQ(info.status, 0) << info.output;
  EXPECT_NE(info.output.find("right_arm  torso_upper -> handover_frame_right, 7 joints"), std::string::npos);
  EXPECT_NE(info.output.find("zero pose in collision: no"), std::string::npos);

  const Outcome fk = run("model fk --chain right_arm --q 0,0,0,0,0,0,0");
  EXPECT_EQ(fk.status, 0) << fk.output;
  EXPECT_NE(fk.output.find("position   -0.034980 -0.196400 -0.452340 m"), std::string::npos) << fk.output;

  const Outcome deg = run("model fk --chain right_arm --deg --q 90,0,0,0,0,0,0");
  EXPECT_NE(deg.output.find("position   0.686040 -0.196400 0.198720 m"), std::string::npos) << deg.output;

  const Outcome custom = run("model fk --chain torso_upper:right_forearm --q 0,0,0,0");
  EXPECT_EQ(custom.status, 0) << custom.output;
}

TEST(Cli, ModelBadInput) {
  const Outcome count = run("model fk --chain right_arm --q 0,0,0");
  EXPECT_EQ(count.status, 2);
  EXPECT_NE(count.output.find("3 values given"), std::string::npos) << count.output;
  const Outcome nan = run("model fk --q 0,0,x,0,0,0,0");
  EXPECT_EQ(nan.status, 2);
  EXPECT_NE(nan.output.find("'x' is not a number"), std::string::npos) << nan.output;
  EXPECT_EQ(run("model fk --chain elbow_arm").status, 2);
  const Outcome broken = run("model info " + kData + "/broken.urdf");
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.output.find("broken.urdf:4: broken URDF"), std::string::npos) << broken.output;
  EXPECT_EQ(run("model info /nonexistent.urdf").status, 2);
}

TEST(Cli, SimRunsAScenarioHeadless) {
  const Outcome r = run("sim --scenario config/scenarios/task02_random_take.yaml --duration 3 --seed 5");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("scenario   random_take (task 2)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
  const Outcome again = run("sim --scenario config/scenarios/task02_random_take.yaml --duration 3 --seed 5");
  // everything but the wall-clock line is the same run
  EXPECT_EQ(r.output.substr(0, r.output.find("SPEED")), again.output.substr(0, again.output.find("SPEED")));
}

TEST(Cli, SimBadInput) {
  const Outcome bad = run("sim --scenario " + kData + "/bad_scenario.yaml");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("bad_scenario.yaml:3:8: giver: expected one of: human robot, got 'nobody'"), std::string::npos)
      << bad.output;
  EXPECT_EQ(run("sim --scenario /nonexistent.yaml").status, 2);
  EXPECT_EQ(run("sim --duration -3").status, 2);
}

TEST(Cli, SnapshotRendersOffscreenWithoutADisplay) {
  const std::string out = ::testing::TempDir() + "/hs_snapshot.png";
  std::remove(out.c_str());
  const Outcome r = run("snapshot --scenario config/scenarios/task02_random_take.yaml --time 2.5 --camera side --size 320x200 --out " + out);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("320x200, side view at t = 2.50 s"), std::string::npos) << r.output;
  std::FILE* f = std::fopen(out.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  unsigned char magic[4] = {0};
  EXPECT_EQ(std::fread(magic, 1, 4, f), 4u);
  std::fclose(f);
  EXPECT_EQ(magic[1], 'P');
  EXPECT_EQ(magic[2], 'N');
}

TEST(Cli, SnapshotBadInput) {
  const Outcome preset = run("snapshot --camera fisheye");
  EXPECT_EQ(preset.status, 2);
  EXPECT_NE(preset.output.find("--camera: unknown preset 'fisheye' (expected operator, participant, top, side, robot-eye)"),
            std::string::npos) << preset.output;
  for (const char* size : {"10x10", "1280", "axb", "9000x100"}) {
    const Outcome r = run(std::string("snapshot --size ") + size);
    EXPECT_EQ(r.status, 2) << size;
    EXPECT_NE(r.output.find("is not WIDTHxHEIGHT"), std::string::npos) << r.output;
  }
  const Outcome late = run("snapshot --time 999");
  EXPECT_EQ(late.status, 2);
  EXPECT_NE(late.output.find("--time: 999 s is outside the scenario (0 to 25 s)"), std::string::npos) << late.output;
  EXPECT_EQ(run("snapshot --time -1").status, 2);
  EXPECT_EQ(run("snapshot --out /nonexistent/dir/x.png --size 64x64 --time 0.1").status, 2);
}

std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  std::string text;
  std::array<char, 4096> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) text.append(buf.data(), n);
  std::fclose(f);
  return text;
}

TEST(Cli, EvalTrackingWritesSummaryCsvAndPlot) {
  const std::string out = ::testing::TempDir() + "/hs_eval_tracking";
  const Outcome r = run("eval-tracking --tasks 3 --persona naive --conditions normal,left_hand --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read_file(out + "/summary.json");
  for (const char* key : {"\"frames\"", "\"median_error_m\"", "\"p95_error_m\"", "\"lost_fraction\"", "\"false_lock_count\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  EXPECT_NE(summary.find("\"trials\": 2"), std::string::npos) << summary;
  EXPECT_FALSE(read_file(out + "/tracking.png").empty());
  EXPECT_NE(read_file(out + "/frames.csv").find("trial,task,persona"), std::string::npos);
}

TEST(Cli, EvalTrackingBadInput) {
  EXPECT_EQ(run("eval-tracking --conditions upside_down").status, 2);
  const Outcome task = run("eval-tracking --tasks 11");
  EXPECT_EQ(task.status, 2);
  EXPECT_NE(task.output.find("no task 11"), std::string::npos) << task.output;
  EXPECT_EQ(run("eval-tracking --persona guru").status, 2);
  EXPECT_EQ(run("eval-tracking --tasks x").status, 2);
}

// A recorded reach as a motion-capture file: rest, a minimum-jerk reach towards the robot, rest.
std::string write_hands(const std::string& name, const std::string& extra_header = "",
                        const std::string& extra_row = "") {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "t,hand_x,hand_y,hand_z%s\n", extra_header.c_str());
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 30.0, tau = std::clamp((t - 1.0) / 1.2, 0.0, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    std::fprintf(f, "%.4f,%.5f,%.5f,%.5f%s\n", t, 1.6 - 0.6 * s, 0.15 - 0.05 * s, 0.85 + 0.2 * s, extra_row.c_str());
  }
  std::fclose(f);
  return path;
}

TEST(Cli, PredictWritesOneRowPerInputRow) {
  const std::string in = write_hands("hands.csv", ",torso_x,torso_y,torso_z", ",1.85,0.0,1.3");
  const std::string out = ::testing::TempDir() + "/otp.csv";
  const Outcome r = run("predict --hands " + in + " --robot-pose 0.44,0,0,0 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("reach onset"), std::string::npos) << r.output;
  const std::string text = read_file(out);
  EXPECT_EQ(text.rfind("t,stage,static_x,static_y,static_z,dynamic_x,dynamic_y,dynamic_z,integrated_x,integrated_y,"
                       "integrated_z,t_end\n", 0), 0u) << text.substr(0, 200);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 102);  // header + 101 rows
  EXPECT_NE(text.find(",locked,"), std::string::npos);
  EXPECT_NE(text.find(",none,,,"), std::string::npos) << "empty fields before the onset";
  // the last row: the integrated OTP is on the hand's end point
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  double t, sx, sy, sz, dx, dy, dz, ix, iy, iz;
  char stage[16];
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%15[a-z],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, stage, &sx, &sy, &sz, &dx, &dy,
                        &dz, &ix, &iy, &iz), 11) << last;
  EXPECT_NEAR(ix, 1.0, 0.01);
  EXPECT_NEAR(iz, 1.05, 0.01);
}

// A person standing far off (1.66 m from the receiver) who leans in: the torso marker 0.15 m in
// front of the pelvis. With body columns the static OTP's distance comes from where the person
// stands (prediction.otp.distance_from: body), an arm and a lean (arm_reach) in front of it.
TEST(Cli, PredictTakesTheStaticOtpsDistanceFromTheBodyColumns) {
  const std::string params = ::testing::TempDir() + "/otp_body.yaml";
  {
    std::ofstream f(params);
    f << "prediction:\n  otp:\n    distance_from: body\n    arm_reach: 0.7\n";
  }
  const auto static_x = [&](const std::string& csv) {
    const std::string out = ::testing::TempDir() + "/otp_body.csv";
    const Outcome r = run("--params " + params + " predict --hands " + csv + " --robot-pose 0.44,0,0,0 --out " + out);
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string text = read_file(out);
    const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
    double t = 0, sx = 0;
    char stage[16];
    EXPECT_EQ(std::sscanf(last.c_str(), "%lf,%15[a-z],%lf", &t, stage, &sx), 3) << last;
    return sx;
  };
  const double with_body = static_x(write_hands("hands_body.csv", ",torso_x,torso_y,torso_z,body_x,body_y",
                                                ",1.95,0.0,1.3,2.1,0.0"));
  const double torso_only = static_x(write_hands("hands_torso.csv", ",torso_x,torso_y,torso_z", ",1.95,0.0,1.3"));
  EXPECT_NEAR(with_body, 2.1 - 0.7, 1e-6);
  EXPECT_NEAR(torso_only, 1.95 - 0.7, 1e-6) << "without a body, the torso stands in";
}

TEST(Cli, PredictBadInputNamesTheLine) {
  const std::string out = ::testing::TempDir() + "/otp_bad.csv";
  const auto write = [](const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : {Case{"t,hand_x,hand_y\n0,1,2\n", ":1: missing column 'hand_z'"},
                        Case{"t,hand_x,hand_y,hand_z\n0,1,2,3\n0.1,1,x2,3\n", ":3: column 'hand_y': 'x2' is not a number"},
                        Case{"t,hand_x,hand_y,hand_z\n0,1,2,3\n0.2,1,2,3\n0.1,1,2,3\n", ":4: time does not increase"}}) {
    const std::string in = write("bad_hands.csv", c.text);
    const Outcome r = run("predict --hands " + in + " --robot-pose 0,0,0,0 --out " + out);
    EXPECT_EQ(r.status, 2) << c.text << r.output;
    EXPECT_NE(r.output.find("bad_hands.csv" + c.expect), std::string::npos) << r.output;
  }
  const std::string good = write_hands("hands_ok.csv");
  const Outcome pose = run("predict --hands " + good + " --robot-pose 0,0,zero,0 --out " + out);
  EXPECT_EQ(pose.status, 2);
  EXPECT_NE(pose.output.find("--robot-pose"), std::string::npos) << pose.output;
  EXPECT_EQ(run("predict --hands " + good + " --robot-pose 0,0,0 --out " + out).status, 2);
  EXPECT_EQ(run("predict --hands /nonexistent.csv --robot-pose 0,0,0,0 --out " + out).status, 2);
  EXPECT_EQ(run("predict --hands " + good + " --robot-pose 0,0,0,0 --method psychic --out " + out).status, 2);
  const Outcome help = run("predict --help");
  EXPECT_NE(help.output.find("wrist_x,wrist_y,wrist_z"), std::string::npos) << "the format is in --help";
}

// The cells of one CSV line (a quoted cell may hold commas).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cell;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) f.push_back(std::exchange(cell, {}));
    else cell += ch;
  }
  f.push_back(cell);
  return f;
}

TEST(Cli, EvalOtpWritesSummaryWithBaselinesAndPlot) {
  const std::string out = ::testing::TempDir() + "/hs_eval_otp";
  const Outcome r = run("eval-otp --tasks 3 --persona naive --trials 2 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read_file(out + "/summary.json");
  for (const char* key : {"\"reaches\"", "\"coarse_box_fraction\"", "\"fine_box_fraction_at_75\"", "\"error_m_at_25\"",
                          "\"error_m_at_50\"", "\"error_m_at_75\"", "\"current_error_m_at_50\"",
                          "\"constvel_error_m_at_75\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  EXPECT_NE(summary.find("\"trials\": 2"), std::string::npos) << summary;
  EXPECT_FALSE(read_file(out + "/otp.png").empty());
  EXPECT_NE(read_file(out + "/steps.csv").find("trial,t,tau,onset,t_end,stage,true_x"), std::string::npos);
  EXPECT_NE(summary.find("\"robot\": \"stack\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"person_gives\""), std::string::npos) << summary;
  {
    // the with-gaps figures add the reaches the tracker lost for a while to the scored ones
    const auto j = nlohmann::json::parse(summary);
    ASSERT_TRUE(j.contains("with_gaps")) << summary;
    EXPECT_GE(j["with_gaps"]["reaches"].get<int>(), j["reaches"].get<int>());
    EXPECT_GE(j["with_gaps"]["coarse_box_count"].get<int>(), j["coarse_box_count"].get<int>());
    // the scored reaches split into those who hand over at a point of their own choosing and in motion
    ASSERT_TRUE(j.contains("own_point")) << summary;
    ASSERT_TRUE(j.contains("in_motion")) << summary;
    EXPECT_EQ(j["own_point"]["reaches"].get<int>() + j["in_motion"]["reaches"].get<int>(), j["reaches"].get<int>());
    EXPECT_EQ(j["own_point"]["coarse_box_count"].get<int>() + j["in_motion"]["coarse_box_count"].get<int>(),
              j["coarse_box_count"].get<int>());
  }
  {
    // reaches.csv ends with the person's truth; in task 3 the person gives, at a distance they chose
    std::istringstream csv(read_file(out + "/reaches.csv"));
    std::string header, line;
    std::getline(csv, header);
    const std::string truth = ",person_gives,style,stop_distance,planned_x,planned_y,planned_z";
    ASSERT_NE(header.find(truth), std::string::npos) << header;
    const std::size_t columns = csv_fields(header).size();
    int rows = 0;
    while (std::getline(csv, line)) {
      const auto f = csv_fields(line);
      ASSERT_EQ(f.size(), columns) << line;
      EXPECT_EQ(f[columns - 6], "1") << line;
      EXPECT_GT(std::stod(f[columns - 4]), 0.7) << line;  // stop distance
      ++rows;
    }
    EXPECT_EQ(rows, 2);
  }
  // the predictor alone, with the scripted arm
  const Outcome scripted = run("eval-otp --tasks 3 --persona naive --trials 1 --robot scripted --out " + out);
  ASSERT_EQ(scripted.status, 0) << scripted.output;
  EXPECT_NE(read_file(out + "/summary.json").find("\"robot\": \"scripted\""), std::string::npos);
  EXPECT_EQ(run("eval-otp --robot puppet --out " + out).status, 2);
}

// Two takers from eval-otp's seed sets (seed 1 trial 135, seeds 500- trial 81): a third of the way
// the fits ended the reach at the newest sample while the tracked hand sped up, eq 8.8 returned the
// hand, and the integrated OTP went 0.27-0.36 m to it and back, out of the coarse box. The hand
// contradicts such a timing (hold_tau): the OTP holds, and the reach stays inside.
TEST(Cli, EvalOtpHoldsTheOtpWhileATimingEndingTheReachIsContradictedByTheHand) {
  const std::string dir = ::testing::TempDir() + "/hs_eval_otp_hold";
  std::filesystem::create_directories(dir);
  {
    std::ofstream off(dir + "/no_hold.yaml");
    off << "prediction:\n  otp:\n    hold_tau: 0\n";
  }
  const auto coarse = [&](const std::string& params, const std::string& trial) {
    const std::string out = dir + "/out";
    const Outcome r = run(params + "eval-otp --trials 1 --threads 1 " + trial + " --out " + out);
    EXPECT_EQ(r.status, 0) << r.output;
    std::istringstream csv(read_file(out + "/reaches.csv"));
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    const auto names = csv_fields(header), cells = csv_fields(row);
    const auto at = std::find(names.begin(), names.end(), "coarse") - names.begin();
    const auto scored = std::find(names.begin(), names.end(), "scored") - names.begin();
    if (cells.size() != names.size() || at >= std::ssize(names) || scored >= std::ssize(names)) {
      ADD_FAILURE() << header << "\n" << row;
      return std::string();
    }
    EXPECT_EQ(cells[scored], "1") << trial << ": the tracker no longer follows this reach";
    return cells[at];
  };
  // task 6 semi seed 581 was the second such reach until stop 38; with the tracker's recovery from
  // the keypoints it stays inside the box without the hold too (none of seeds 500-, 2000-, 3000- flips)
  for (const char* trial : {"--tasks 10 --persona naive --seed 136"}) {
    EXPECT_EQ(coarse("", trial), "1") << trial;
    EXPECT_EQ(coarse("--params " + dir + "/no_hold.yaml ", trial), "0")
        << trial << ": the reach no longer shows the timing ending it while the hand is on its way";
  }
}

TEST(Cli, EvalTransferWritesSummaryCsvAndPlot) {
  const std::string out = ::testing::TempDir() + "/hs_eval_transfer";
  const Outcome r = run("eval-transfer --tasks 8 --persona naive --trials 1 --seed 44 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read_file(out + "/summary.json");
  for (const char* key : {"\"trials\": 1", "\"false_trigger_count\"", "\"missed_count\"", "\"median_latency_s\"",
                          "\"visual_share\"", "\"per_task\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  EXPECT_NE(read_file(out + "/transfers.csv").find("trial,task,name,persona,seed,threshold_factor"), std::string::npos);
  EXPECT_FALSE(read_file(out + "/transfer.png").empty());
}

TEST(Cli, EvaluateWritesSummaryCsvReportAndPlots) {
  const std::string out = ::testing::TempDir() + "/hs_evaluate";
  const Outcome r = run("evaluate --tasks 2 --persona expert --trials 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("evaluate: 1 trials"), std::string::npos) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(read_file(out + "/summary.json"), nullptr, false);
  ASSERT_TRUE(summary.is_object()) << read_file(out + "/summary.json");
  for (const char* key : {"trials", "success", "drops", "stuck", "missed", "success_rate", "reach_median_s",
                          "transfer_median_s", "retreat_median_s", "visual_share", "in_motion", "per_task", "thesis"})
    EXPECT_TRUE(summary.contains(key)) << key << "\n" << summary.dump(2);
  ASSERT_TRUE(summary["trials"].is_number_integer());
  EXPECT_EQ(summary["trials"].get<int>(), 1);
  int outcomes = 0;
  for (const char* key : {"success", "drops", "stuck", "missed"}) outcomes += summary.value(key, -100);
  EXPECT_EQ(outcomes, 1) << "every trial has exactly one outcome";
  ASSERT_TRUE(summary["per_task"].contains("2")) << summary.dump(2);
  EXPECT_EQ(summary["per_task"]["2"].value("trials", 0), 1);
  EXPECT_EQ(summary["thesis"].value("trials", 0), 138);
  EXPECT_DOUBLE_EQ(summary["thesis"].value("visual_share", 0.0), 0.51);
  const std::string csv = read_file(out + "/trials.csv");
  EXPECT_EQ(csv.find("trial,task,name,persona_choice,persona"), 0u) << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << "header + one trial";
  const std::string report = read_file(out + "/report.md");
  EXPECT_NE(report.find("evaluate --tasks 2 --persona expert --trials 1"), std::string::npos) << "the command line";
  for (const char* png : {"outcomes.png", "trigger_modality.png", "phase_durations.png", "duration_histograms.png"}) {
    EXPECT_GT(read_file(out + "/" + png).size(), 1000u) << png;
    EXPECT_NE(report.find(std::string("](") + png + ")"), std::string::npos) << png << " is embedded in the report";
  }
}

TEST(Cli, EvaluateBadInputNamesTheFlag) {
  const Outcome task = run("evaluate --tasks 11 --out " + ::testing::TempDir() + "/hs_evaluate_bad");
  EXPECT_EQ(task.status, 2) << task.output;
  EXPECT_NE(task.output.find("--tasks"), std::string::npos) << task.output;
  EXPECT_NE(task.output.find("no task 11"), std::string::npos) << task.output;
  const Outcome persona = run("evaluate --persona guru");
  EXPECT_EQ(persona.status, 2);
  EXPECT_NE(persona.output.find("--persona"), std::string::npos) << persona.output;
  const Outcome threads = run("evaluate --threads -1");
  EXPECT_EQ(threads.status, 2);
  EXPECT_NE(threads.output.find("--threads"), std::string::npos) << threads.output;
  EXPECT_EQ(run("evaluate --trials 0").status, 2);
}

TEST(Cli, ReachMapWritesItsSummaryCsvAndPlots) {
  const std::string out = ::testing::TempDir() + "/hs_reach_map";
  // a coarse grid (0.25 m: 3 x 5 x 5 targets) keeps the test short; the full map is 0.05 m
  const Outcome r = run("reach-map --arm right --step 0.25 --threads 2 --no-3d --out " + out);
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = read_file(out + "/summary.json");
  for (const char* key : {"\"targets\": 75", "\"rejected\"", "\"reached\"", "\"collision_stop\"", "\"timeout\"",
                          "\"wall_s\"", "\"colliding_commands_sent\": 0"})
    EXPECT_NE(summary.find(key), std::string::npos) << key << "\n" << summary;
  const std::string csv = read_file(out + "/reach_map.csv");
  EXPECT_EQ(csv.find("index,x,y,z,outcome,bt,time,final_error"), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 76);
  EXPECT_NE(csv.find(",reached,"), std::string::npos) << "some target is reached";
  EXPECT_NE(csv.find(",rejected,"), std::string::npos) << "some target is out of reach";
  for (const char* png : {"/reach_map.png", "/final_error.png", "/at_paths.png"})
    EXPECT_FALSE(read_file(out + png).empty()) << png;
  const Outcome bad = run("reach-map --arm middle --out " + out);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--arm: 'middle': expected right or left"), std::string::npos) << bad.output;
}

}  // namespace

