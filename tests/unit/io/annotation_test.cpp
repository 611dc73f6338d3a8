// Annotation of recorded decisions: handovers cut at the robot's return to idle, their phase start
// times, measures, trigger and outcome; and the comparison of a re-run with the recording.
#include "hs/io/annotation.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace hs {
namespace {

std::vector<RecordedDecision> two_handovers() {
  return {
      {1.0, "idle", "approach", "person_near: 2.9 m"},
      {3.0, "approach", "base_reach", "onset"},
      {4.5, "base_reach", "adapt", "base_done"},
      {5.0, "", "transfer triggered", "force"},  // a transfer trigger, not a transition
      {5.0, "adapt", "transfer", "force"},
      {6.0, "transfer", "adapt", "regrasp"},
      {7.0, "adapt", "transfer", "visual"},
      {8.5, "transfer", "retreat", "verified"},
      {11.0, "retreat", "idle", "at_ready"},
      // an approach that never led to a reach is no handover
      {12.0, "idle", "approach", "person_near"},
      {13.0, "approach", "idle", "person_left"},
      {14.0, "idle", "approach", "person_near"},
      {15.0, "approach", "base_reach", "operator"},
      {16.0, "base_reach", "stopped", "emergency_stop"},
  };
}

TEST(Annotation, CutsHandoversAndMeasuresThem) {
  const auto h = annotate(two_handovers());
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].index, 1);
  EXPECT_EQ(h[0].outcome, "success");
  EXPECT_DOUBLE_EQ(*h[0].approach, 1.0);
  EXPECT_DOUBLE_EQ(*h[0].reaction_time(), 2.0);
  EXPECT_DOUBLE_EQ(*h[0].reach_time(), 2.0);     // reach start to the first trigger
  EXPECT_DOUBLE_EQ(*h[0].transfer_time(), 3.5);  // first trigger to verified, the regrasp included
  EXPECT_DOUBLE_EQ(*h[0].retreat_time(), 2.5);
  EXPECT_EQ(h[0].trigger, "force");
  EXPECT_EQ(h[0].reach_cause, "onset");
  EXPECT_EQ(h[0].transfer_cause, "verified");
  EXPECT_EQ(h[0].regrasps, 1);
  EXPECT_EQ(h[1].outcome, "stopped");
  EXPECT_DOUBLE_EQ(*h[1].approach, 14.0);  // not the approach the person walked away from
  EXPECT_FALSE(h[1].end.has_value());      // the recording ended in the stop
  EXPECT_FALSE(h[1].transfer_time().has_value());
}

TEST(Annotation, WritesOneCsvRowPerHandover) {
  const std::string file = ::testing::TempDir() + "/annotation.csv";
  write_annotation_csv(file, annotate(two_handovers()));
  std::ifstream in(file);
  std::string header, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header.substr(0, 28), "handover,outcome,approach_s,");
  EXPECT_EQ(row1, "1,success,1.000,3.000,4.500,5.000,8.500,11.000,2.000,2.000,3.500,2.500,onset,force,verified,1");
  EXPECT_EQ(row2, "2,stopped,14.000,15.000,,,,,1.000,,,,operator,,,0");
}

TEST(Annotation, AComparisonNamesWhatDiffersAndAPrematureRelease) {
  const auto recorded = annotate(two_handovers());
  EXPECT_TRUE(compare_handovers(recorded, recorded, {true, false}, {4.9, std::nullopt})[0].same);

  auto changed = two_handovers();
  changed[3] = {4.6, "", "transfer triggered", "visual"};
  changed[4] = {4.6, "adapt", "transfer", "visual"};
  const auto rerun = annotate(changed);
  // the robot gave the object; the person first held it at 4.9 s: a release at 4.6 s is premature
  const auto c = compare_handovers(recorded, rerun, {true, false}, {4.9, std::nullopt});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c[0].same);
  EXPECT_TRUE(c[0].premature_release);
  EXPECT_NEAR(*c[0].trigger_shift, -0.4, 1e-12);
  std::string all;
  for (const auto& d : c[0].differences) all += d + ";";
  EXPECT_NE(all.find("transfer 0.400 s earlier"), std::string::npos) << all;
  EXPECT_NE(all.find("trigger force -> visual"), std::string::npos) << all;
  EXPECT_TRUE(c[1].same);
  // the robot received: an earlier trigger is no premature release
  EXPECT_FALSE(compare_handovers(recorded, rerun, {false, false}, {})[0].premature_release);
  // a re-run that never reached
  EXPECT_EQ(compare_handovers(recorded, {}, {}, {})[0].differences.front(), "no reach in the re-run");
}

}  // namespace
}  // namespace hs
