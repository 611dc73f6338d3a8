#include "hs/common/error.hpp"
#include "hs/mr/topics.hpp"

#include <gtest/gtest.h>

namespace hs::mr {
namespace {

TEST(TopicTree, BuildsVersionedTopicsPerSiteAndRobot) {
  const TopicTree t("csra", "floka");
  EXPECT_EQ(t.root(), "hs/v1/csra/floka");
  EXPECT_EQ(t.state(), "hs/v1/csra/floka/state");
  EXPECT_EQ(t.params_set(), "hs/v1/csra/floka/params/set");
  EXPECT_EQ(t.headset_pose("hl2-a"), "hs/v1/csra/floka/headset/hl2-a/pose");
  EXPECT_EQ(t.headset_pose_filter(), "hs/v1/csra/floka/headset/+/pose");
}

TEST(TopicTree, RejectsWildcardsAndSeparators) {
  for (const char* bad : {"", "a/b", "a+", "#", "with space"}) {
    EXPECT_THROW(TopicTree(bad, "floka"), InputError) << bad;
    EXPECT_THROW(TopicTree("lab", bad), InputError) << bad;
  }
  const TopicTree t("lab", "floka");
  EXPECT_THROW(t.headset_pose("x/y"), InputError);
}

}  // namespace
}  // namespace hs::mr
