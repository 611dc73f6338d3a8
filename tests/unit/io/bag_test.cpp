// ROS 1 bags written by another tool — Debian's python3 rosbag, driven by the test, with each of
// its compressions — read by our summary: topics, types, counts, rates, time span; and files that
// are no bag, a truncated bag, a missing one, an empty one.
#include "hs/common/error.hpp"
#include "hs/io/bag.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace hs {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/hs_bag_test_XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// 2 s of joint states at 100 Hz and wrist wrenches at 50 Hz from t = 100 s, `n` joint states
void write_bag_with_python(const fs::path& bag, const std::string& compression, int n = 200) {
  const fs::path script = bag.parent_path() / "write_bag.py";
  std::ofstream(script) << "import sys, rosbag, rospy\n"
                           "from sensor_msgs.msg import JointState\n"
                           "from geometry_msgs.msg import WrenchStamped\n"
                           "with rosbag.Bag(sys.argv[1], 'w', compression=sys.argv[2]) as bag:\n"
                           "    for i in range(int(sys.argv[3])):\n"
                           "        t = rospy.Time.from_sec(100.0 + i * 0.01)\n"
                           "        js = JointState(); js.header.stamp = t; js.name = ['j0', 'j1']; js.position = [0.1 * i, 0.2]\n"
                           "        bag.write('/joint_states', js, t)\n"
                           "        if i % 2 == 0:\n"
                           "            w = WrenchStamped(); w.header.stamp = t; w.wrench.force.x = 1.0\n"
                           "            bag.write('/force_torque/right', w, t)\n";
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + bag.string() + " " + compression + " " +
                          std::to_string(n);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Bag, ReadsWhatPythonRosbagWrote) {
  for (const char* compression : {"none", "lz4", "bz2"}) {
    SCOPED_TRACE(compression);
    TempDir dir;
    const fs::path file = dir.path / "trial.bag";
    write_bag_with_python(file, compression);
    const BagSummary b = summarize_bag(file);
    EXPECT_EQ(b.version, 200u);
    EXPECT_EQ(b.messages, 300u);
    EXPECT_NEAR(b.start, 100.0, 1e-6);
    EXPECT_NEAR(b.end, 101.99, 1e-6);
    EXPECT_NEAR(b.duration(), 1.99, 1e-6);
    EXPECT_EQ(b.bytes, fs::file_size(file));
    ASSERT_EQ(b.topics.size(), 2u);
    EXPECT_EQ(b.topics[0].topic, "/force_torque/right");  // sorted by name
    EXPECT_EQ(b.topics[0].type, "geometry_msgs/WrenchStamped");
    EXPECT_EQ(b.topics[0].messages, 100u);
    EXPECT_NEAR(b.topics[0].rate(), 50.0, 1e-6);
    EXPECT_EQ(b.topics[1].topic, "/joint_states");
    EXPECT_EQ(b.topics[1].type, "sensor_msgs/JointState");
    EXPECT_EQ(b.topics[1].messages, 200u);
    EXPECT_NEAR(b.topics[1].rate(), 100.0, 1e-6);
    EXPECT_TRUE(b.warnings.empty());
  }
}

TEST(Bag, AnEmptyBagOpensWithAWarning) {
  TempDir dir;
  const fs::path file = dir.path / "empty.bag";
  write_bag_with_python(file, "none", 0);
  const BagSummary b = summarize_bag(file);
  EXPECT_EQ(b.messages, 0u);
  EXPECT_TRUE(b.topics.empty());
  ASSERT_EQ(b.warnings.size(), 1u);
  EXPECT_NE(b.warnings[0].find("no messages"), std::string::npos);
}

// the error names the file and says what is wrong; nothing crashes
void expect_input_error(const fs::path& file, const std::string& says) {
  try {
    summarize_bag(file);
    ADD_FAILURE() << file << " was read";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(says), std::string::npos) << what;
  }
}

TEST(Bag, MalformedFilesFailWithTheFileAndTheProblem) {
  TempDir dir;
  const fs::path good = dir.path / "good.bag";
  write_bag_with_python(good, "lz4");
  // truncated: the first half of a bag (the recorder killed before it wrote the index)
  const fs::path cut = dir.path / "truncated.bag";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_input_error(cut, "cannot read the bag");
  // not a bag at all
  const fs::path junk = dir.path / "junk.bag";
  std::ofstream(junk) << "t,hand_x,hand_y,hand_z\n0,1,2,3\n";
  expect_input_error(junk, "not a ROS 1 bag");
  // a bag header and nothing else
  const fs::path header_only = dir.path / "header.bag";
  std::ofstream(header_only) << "#ROSBAG V2.0\n";
  expect_input_error(header_only, "cannot read the bag");
  expect_input_error(dir.path / "missing.bag", "no such bag file");
}

}  // namespace
}  // namespace hs
