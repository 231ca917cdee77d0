// soty::ClassSet: the paper's default, parsing, unknown / repeated names, names of values,
// the files' description, the label tool's keys; ClassOutputs.
#include <gtest/gtest.h>

#include <string>

#include "soty/features/labels.hpp"

namespace soty {
namespace {

TEST(ClassSet, DefaultIsThePapersTwoClasses) {
  const ClassSet s;
  EXPECT_TRUE(s.IsPaper());
  EXPECT_EQ(s.size(), 2);
  EXPECT_EQ(s.Name(LabelClass::kNone), "none");
  EXPECT_EQ(s.Name(LabelClass::kSweepBall), "sweep_ball");
  EXPECT_EQ(s.Name(LabelClass::kBlock), "block");
  EXPECT_EQ(s.Name(static_cast<LabelClass>(3)), "unknown");
  EXPECT_EQ(s.Description(), "0 none, 1 sweep_ball, 2 block");
  EXPECT_EQ(s.Joined(), "sweep_ball,block");
  EXPECT_FALSE(s.Contains(static_cast<LabelClass>(3)));
}

TEST(ClassSet, ParsesKnownNamesInOrder) {
  std::string why;
  const auto s = ClassSet::Parse("keeper_out, sweep_ball,guard", &why);
  ASSERT_TRUE(s) << why;
  EXPECT_FALSE(s->IsPaper());
  EXPECT_EQ(s->names(), (std::vector<std::string>{"keeper_out", "sweep_ball", "guard"}));
  EXPECT_EQ(s->Find("keeper_out"), ClassAt(0));
  EXPECT_EQ(s->Find("guard"), static_cast<LabelClass>(3));
  EXPECT_EQ(s->Find("none"), LabelClass::kNone);
  EXPECT_FALSE(s->Find("block"));
  EXPECT_EQ(s->Description(), "0 none, 1 keeper_out, 2 sweep_ball, 3 guard");
  EXPECT_EQ(ClassIndex(ClassAt(2)), 2);
  // Order matters: the same names in another order are another set.
  EXPECT_NE(*ClassSet::Parse("block,sweep_ball", &why), ClassSet::Paper());
}

TEST(ClassSet, RefusesUnknownRepeatedNoneAndEmpty) {
  std::string why;
  EXPECT_FALSE(ClassSet::Parse("sweep_ball,teleport", &why));
  EXPECT_NE(why.find("unknown class 'teleport'"), std::string::npos) << why;
  EXPECT_NE(why.find("clear_wing"), std::string::npos) << why;  // the known names listed
  EXPECT_FALSE(ClassSet::Parse("block,block", &why));
  EXPECT_NE(why.find("'block' is given twice"), std::string::npos) << why;
  EXPECT_FALSE(ClassSet::Parse("none,block", &why));
  EXPECT_NE(why.find("'none'"), std::string::npos) << why;
  EXPECT_FALSE(ClassSet::Parse("", &why));
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
}

TEST(ClassSet, EachKnownClassHasItsOwnKey) {
  EXPECT_EQ(ClassKeyDigit("none"), 0);
  EXPECT_EQ(ClassKeyDigit("sweep_ball"), 1);
  EXPECT_EQ(ClassKeyDigit("block"), 2);
  EXPECT_EQ(ClassKeyDigit("guard"), 3);
  EXPECT_EQ(ClassKeyDigit("keeper_out"), 4);
  EXPECT_EQ(ClassKeyDigit("clear_wing"), 5);
  EXPECT_EQ(ClassKeyDigit("teleport"), -1);
}

TEST(ClassOutputs, HoldsKValuesAndConvertsFromThePapersPair) {
  ClassOutputs o(3);
  EXPECT_EQ(o.size(), 3);
  EXPECT_EQ(o.Max(), 0.0);
  o[1] = 0.7;
  o[2] = 0.4;
  EXPECT_EQ(o.Max(), 0.7);
  const ClassOutputs paper = std::array<double, 2>{0.25, 0.5};
  EXPECT_EQ(paper.size(), 2);
  EXPECT_EQ(paper[1], 0.5);
  const std::array<double, 2> back = paper;
  EXPECT_EQ(back[0], 0.25);
  EXPECT_EQ(ClassOutputs().Max(), 0.0);
}

}  // namespace
}  // namespace soty
