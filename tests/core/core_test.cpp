#include <gtest/gtest.h>

#include <string>

#include "articover/core/error.h"
#include "articover/core/numbers.h"
#include "articover/core/text.h"
#include "articover/core/yaml_reader.h"

using namespace articover;

namespace {

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Numbers, AcceptsWholeFiniteNumbersOnly) {
  EXPECT_EQ(ParseFinite("1.5"), 1.5);
  EXPECT_EQ(ParseFinite(" 2"), 2.0);
  EXPECT_EQ(ParseFinite("+3"), 3.0);
  EXPECT_EQ(ParseFinite("-0.25"), -0.25);
  EXPECT_EQ(ParseFinite("1e-3"), 1e-3);
  ASSERT_TRUE(ParseFinite("1e-400").has_value());  // underflow reads as (nearly) zero
  EXPECT_LT(*ParseFinite("1e-400"), 1e-300);
  for (const char* bad :
       {"", " ", "abc", "1.5x", "1,5", "inf", "-inf", "nan", "1e999", "+-1", "++1", "2 "}) {
    EXPECT_FALSE(ParseFinite(bad).has_value()) << "'" << bad << "'";
  }
}

TEST(Numbers, ErrorsNameTheElementAndTheText) {
  EXPECT_EQ(ErrorOf([] { ParseNumber("abc", "w.yaml", "costs.alpha"); }),
            "w.yaml: costs.alpha: 'abc' is not a number");
  EXPECT_EQ(ErrorOf([] { ParseNumber("inf", "", "--far"); }), "--far: must be finite, got 'inf'");
  EXPECT_EQ(ParseNumber("0.5", "", "x"), 0.5);
}

TEST(Numbers, BlankSeparatedListsHaveTheirCount) {
  EXPECT_EQ(ParseBlankSeparated(" 1 2\t3 ", 3, "a.urdf", "origin.xyz"),
            (std::vector<double>{1, 2, 3}));
  EXPECT_NE(ErrorOf([] {
              ParseBlankSeparated("1 2", 3, "a.urdf", "origin.xyz");
            }).find("expected 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParseBlankSeparated("1 x 3", 3, "a.urdf", "origin.xyz");
            }).find("not a list of numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParseBlankSeparated("1 nan 3", 3, "a.urdf", "origin.xyz");
            }).find("NaN or infinite"),
            std::string::npos);
}

TEST(Text, DidYouMeanFindsCloseWordsOnly) {
  EXPECT_EQ(DidYouMean("horizn", {"horizon", "beam"}), "horizon");
  EXPECT_EQ(DidYouMean("zzzzzzzz", {"horizon", "beam"}), "");
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(JoinComma({"a", "b", "c"}), "a, b, c");
}

TEST(StrictYaml, DuplicateAndUnknownKeysAreErrorsWithLines) {
  const YAML::Node dup = YAML::Load("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(ErrorOf([&] { StrictYamlMap m(dup, "", "f.yaml"); }),
            "f.yaml: a: duplicate key (line 3)");
  const YAML::Node typo = YAML::Load("alpha: 1\nbta: 2\n");
  const StrictYamlMap m(typo, "costs", "f.yaml");
  EXPECT_EQ(ErrorOf([&] {
              m.RejectUnknown({"alpha", "beta"});
            }),
            "f.yaml: costs.bta: unknown key 'bta' (did you mean beta?); known: alpha, beta "
            "(line 2)");
  EXPECT_EQ(m.keys(), (std::vector<std::string>{"alpha", "bta"}));
  StrictYamlMap unread(typo, "", "f.yaml");
  unread.Number("alpha", 0.0);
  EXPECT_EQ(ErrorOf([&] { unread.Finish(); }), "f.yaml: bta: unknown key (line 2)");
  EXPECT_EQ(ErrorOf([] { StrictYamlMap(YAML::Load("[1, 2]"), "roi", "f.yaml"); }),
            "f.yaml: roi: expected a mapping, got a list (line 1)");
}

TEST(StrictYaml, NumbersAreStrictAndFinite) {
  StrictYamlMap m(YAML::Load("a: 0.5\nb: .inf\nc: 1.5m\nd: [1, 2, 3]\ne: 7\n"), "", "f.yaml");
  EXPECT_EQ(m.Number("a", 0.0), 0.5);
  EXPECT_EQ(ErrorOf([&] { m.Number("b", 0.0); }), "f.yaml: b: must be finite, got '.inf' (line 2)");
  EXPECT_EQ(ErrorOf([&] { m.Number("c", 0.0); }),
            "f.yaml: c: expected a number, got '1.5m' (line 3)");
  EXPECT_EQ(m.Vector("d", 3, {}), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(m.Integer("e", 0), 7);
  EXPECT_EQ(m.Number("missing", 4.0), 4.0);
}
