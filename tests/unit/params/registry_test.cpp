#include "hs/params/registry.hpp"

#include <gtest/gtest.h>

#include <set>

namespace hs {
namespace {

TEST(ParamRegistry, DescribesEveryFieldOnceWithItsDefault) {
  const ParamRegistry reg;
  ASSERT_FALSE(reg.specs().empty());
  std::set<std::string> names;
  for (const auto& s : reg.specs()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_FALSE(s.doc.empty()) << s.name << " has no meaning";
    EXPECT_EQ(reg.get(Params{}, s.name), s.default_value) << s.name;
    EXPECT_FALSE(s.check(s.default_value).has_value()) << s.name;
  }
  const ParamSpec* padding = reg.find("model.collision.padding");
  ASSERT_NE(padding, nullptr);
  EXPECT_EQ(padding->type, ParamType::kDouble);
  EXPECT_EQ(padding->unit, "m");
  EXPECT_DOUBLE_EQ(std::get<double>(padding->default_value), 0.005);
  EXPECT_EQ(reg.find("model.collision"), nullptr);
  EXPECT_TRUE(reg.is_group("model.collision"));
  EXPECT_TRUE(reg.is_group("model"));
  EXPECT_FALSE(reg.is_group("model.collision.padding"));
}

TEST(ParamRegistry, SetAndGetByName) {
  const ParamRegistry reg;
  Params p;
  reg.set(p, "object.mass", 0.35);
  EXPECT_DOUBLE_EQ(p.object.mass, 0.35);
  reg.set(p, "object.mass", std::int64_t{1});  // integers are numbers too
  EXPECT_DOUBLE_EQ(p.object.mass, 1.0);
  reg.set(p, "model.collision.allowed_pairs", std::vector<std::string>{"a:b"});
  EXPECT_EQ(p.model.collision.allowed_pairs, std::vector<std::string>{"a:b"});
  reg.set(p, "model.collision.allow_colliding_at_zero", false);
  EXPECT_FALSE(p.model.collision.allow_colliding_at_zero);
  EXPECT_EQ(reg.diff(Params{}, p),
            (std::vector<std::string>{"model.collision.allow_colliding_at_zero", "model.collision.allowed_pairs",
                                      "object.mass"}));
}

TEST(ParamRegistry, RejectsWrongTypeRangeAndNameWithoutChangingAnything) {
  const ParamRegistry reg;
  Params p;
  const Params before = p;
  try {
    reg.set(p, "object.mass", 7.5);
    FAIL() << "out of range accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object.mass out of range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 3]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reg.set(p, "object.mass", std::string("heavy")), InputError);
  EXPECT_THROW(reg.set(p, "object.mass", std::nan("")), InputError);
  EXPECT_THROW(reg.set(p, "model.urdf", 3.0), InputError);
  try {
    reg.set(p, "object.mas", 0.3);
    FAIL() << "unknown name accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean object.mass"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(reg.diff(before, p).empty());
}

TEST(ParamRegistry, ValidateReportsOutOfRangeFields) {
  const ParamRegistry reg;
  Params p;
  p.object.radius = -1.0;
  p.model.collision.padding = 0.2;
  const auto problems = reg.validate(p);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].message.find("model.collision.padding"), std::string::npos);
  EXPECT_NE(problems[1].message.find("object.radius"), std::string::npos);
}

TEST(ParamRegistry, SuggestsNearbyNames) {
  const ParamRegistry reg;
  const auto near = reg.suggest("model.colision.padding");
  ASSERT_FALSE(near.empty());
  EXPECT_EQ(near.front(), "model.collision.padding");
  EXPECT_TRUE(reg.suggest("completely.unrelated.words.here").empty());
}

}  // namespace
}  // namespace hs
