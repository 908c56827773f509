/// \file test_op_count.cpp
/// Table 11.1 counted: the operations of one steady-state step of every law, instantiated
/// with CountingScalar, equal our derived closed forms for N = 1..8 (fixed and dynamic size,
/// diagonal and full gains). A change that adds work to a law's hot path fails here.

#include <gtest/gtest.h>

#include <string>

#include "tmtj/analysis/op_count.hpp"

namespace tmtj::opcount {
namespace {

std::string describe(const OpCounts& c) {
  return "mul " + std::to_string(c.mul) + ", add " + std::to_string(c.add) + ", div " +
         std::to_string(c.div) + ", exp " + std::to_string(c.exp) + ", sqrt " +
         std::to_string(c.sqrt) + ", pow " + std::to_string(c.pow) + ", other " +
         std::to_string(c.other) + ", abs " + std::to_string(c.abs) + ", neg " +
         std::to_string(c.neg);
}

TEST(CountingScalar, CountsEachKindOfOperation) {
  op_counter() = {};
  const CountingScalar a(2.0), b(3.0);
  CountingScalar c = a * b + a - b / a;  // 1 mul, 2 add, 1 div
  c = -c;                                // 1 neg
  c = exp(c) + sqrt(a) + pow(a, b) + abs(c) + log(a);  // exp, sqrt, pow, abs, other, 4 add
  const bool cmp = a < b && a != b;                     // comparisons: not counted
  EXPECT_TRUE(cmp);
  const OpCounts k = op_counter();
  EXPECT_EQ(k.mul, 1);
  EXPECT_EQ(k.add, 6);
  EXPECT_EQ(k.div, 1);
  EXPECT_EQ(k.neg, 1);
  EXPECT_EQ(k.exp, 1);
  EXPECT_EQ(k.sqrt, 1);
  EXPECT_EQ(k.pow, 1);
  EXPECT_EQ(k.abs, 1);
  EXPECT_EQ(k.other, 1);
  EXPECT_EQ(k.flops(), 1 + 6 + 1 + 4);
  EXPECT_DOUBLE_EQ(a.value() * b.value(), static_cast<double>(a * b));
}

TEST(CountingScalar, WorksAsAnEigenScalar) {
  Eigen::Matrix<CountingScalar, 3, 3> m = Eigen::Matrix<CountingScalar, 3, 3>::Identity();
  Eigen::Matrix<CountingScalar, 3, 1> v(1.0, 2.0, 3.0);
  op_counter() = {};
  const Eigen::Matrix<CountingScalar, 3, 1> r = m * v;
  EXPECT_EQ(op_counter().mul, 9);
  EXPECT_EQ(op_counter().add, 6);
  EXPECT_DOUBLE_EQ(r(2).value(), 3.0);
  EXPECT_TRUE(r.allFinite());
}

struct Case {
  CountedLaw law;
  Sizing sizing;
  GainPath gains;
};

class LawCounts : public ::testing::TestWithParam<Case> {};

TEST_P(LawCounts, EqualOurDerivedFormulaForN1To8) {
  const Case c = GetParam();
  for (int n = 1; n <= kMaxCountedN; ++n) {
    SCOPED_TRACE(std::string(to_string(c.law)) + ", " + std::string(to_string(c.sizing)) +
                 ", " + std::string(to_string(c.gains)) + ", N = " + std::to_string(n));
    const LawOpCount r = count_law_ops(c.law, n, c.gains, c.sizing);
    ASSERT_GE(r.total.mul, 0) << "the counted update() did not return Status::Ok";
    EXPECT_EQ(r.took_diagonal_path, c.gains == GainPath::diagonal || n == 1);
    const OpCounts want = expected_law_ops(c.law, n, c.gains, c.sizing);
    EXPECT_EQ(r.law_ops(), want) << "counted:  " << describe(r.law_ops())
                                 << "\nexpected: " << describe(want);
    const OpCounts guards = expected_guard_ops(c.law, n);
    EXPECT_EQ(r.guards, guards) << "counted:  " << describe(r.guards)
                                << "\nexpected: " << describe(guards);
    if (is_mb(c.law)) {
      // The condition estimate: nothing for N = 1; otherwise a few triangular solves.
      if (n == 1) {
        EXPECT_EQ(r.rcond, OpCounts{});
      } else {
        EXPECT_GT(r.rcond.mul, 0);
        EXPECT_LE(r.rcond.mul, 12 * n * n);
      }
    } else {
      EXPECT_EQ(r.rcond, OpCounts{});
    }
  }
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  std::string law;
  switch (c.law) {
    case CountedLaw::tj: law = "Tj"; break;
    case CountedLaw::mtj: law = "Mtj"; break;
    case CountedLaw::tmtj: law = "Tmtj"; break;
    case CountedLaw::mb_task_space: law = "MbTaskSpace"; break;
    case CountedLaw::mb_joint_space: law = "MbJointSpace"; break;
  }
  return law + (c.sizing == Sizing::fixed ? "Fixed" : "Dynamic") +
         (c.gains == GainPath::diagonal ? "DiagonalGains" : "FullGains");
}

std::vector<Case> all_cases() {
  std::vector<Case> v;
  for (CountedLaw l : kCountedLaws)
    for (Sizing s : {Sizing::fixed, Sizing::dynamic})
      for (GainPath g : {GainPath::diagonal, GainPath::full}) v.push_back({l, s, g});
  return v;
}

INSTANTIATE_TEST_SUITE_P(AllLaws, LawCounts, ::testing::ValuesIn(all_cases()), case_name);

// The chapter's setting (fixed size, N <= 7) in plain closed forms, beside Table 11.1.
TEST(LawCounts, ClosedFormsBesideTheChapter) {
  for (int n = 1; n <= 7; ++n) {
    SCOPED_TRACE("N = " + std::to_string(n));
    const std::int64_t N = n;
    auto law = [&](CountedLaw l, GainPath g) {
      return count_law_ops(l, n, g, Sizing::fixed).law_ops();
    };
    // TJ, full gains: exactly Table 11.1.
    EXPECT_EQ(law(CountedLaw::tj, GainPath::full).mul, chapter_count(CountedLaw::tj, n).mul);
    EXPECT_EQ(law(CountedLaw::tj, GainPath::full).add, chapter_count(CountedLaw::tj, n).add);
    // TJ, diagonal gains: N^2 + 2N / N^2.
    EXPECT_EQ(law(CountedLaw::tj, GainPath::diagonal).mul, N * N + 2 * N);
    EXPECT_EQ(law(CountedLaw::tj, GainPath::diagonal).add, N * N);
    // MTJ, full gains: the text's 3N^2 + N + 2 / 3N^2 - N + 1 with the switching gain's
    // 2 mul + 1 add counted per axis: 3N^2 + 3N / 3N^2.
    const ChapterCount mtj = chapter_count(CountedLaw::mtj, n);
    EXPECT_EQ(law(CountedLaw::mtj, GainPath::full).mul, mtj.mul + 2 * (N - 1));
    EXPECT_EQ(law(CountedLaw::mtj, GainPath::full).add, mtj.add + (N - 1));
    EXPECT_EQ(law(CountedLaw::mtj, GainPath::diagonal).mul, N * N + 5 * N);
    EXPECT_EQ(law(CountedLaw::mtj, GainPath::diagonal).add, N * N + 2 * N);
    // TMTJ: N^2 + 10N / N^2 + 5N, N div, N exp, N sqrt, no pow (s = 1.5); at N <= 2 the
    // regrouped a^1.5 (tmtj.hpp's neg_ratio_to_s) adds 2N mul, N sqrt and 3N abs (2N of them
    // its range check's).
    const OpCounts t = law(CountedLaw::tmtj, GainPath::diagonal);
    const std::int64_t regrouped = N <= 2 ? N : 0;
    EXPECT_EQ(t.mul, N * N + 10 * N + 2 * regrouped);
    EXPECT_EQ(t.add, N * N + 5 * N);
    EXPECT_EQ(t.div, N);
    EXPECT_EQ(t.exp, N);
    EXPECT_EQ(t.sqrt, N + regrouped);
    EXPECT_EQ(t.abs, N + 3 * regrouped);
    EXPECT_EQ(t.pow, 0);
    // MB joint space: s2 + 3N^2 mul, below the chapter's 2N^3 + 7N^2.
    const std::int64_t s2 = (N - 1) * N * (2 * N - 1) / 6;
    const OpCounts mj = law(CountedLaw::mb_joint_space, GainPath::diagonal);
    EXPECT_EQ(mj.mul, s2 + 3 * N * N);
    EXPECT_EQ(mj.add, s2 + 4 * N * N);
    EXPECT_LT(mj.mul, chapter_count(CountedLaw::mb_joint_space, n).mul);
    // MB task space, N = 2 (its two solves with N right-hand sides column by column, as
    // 2N vector solves): 2N^3 + s2 + 2N^2 + N.
    if (n == 2) {
      const OpCounts mt = law(CountedLaw::mb_task_space, GainPath::diagonal);
      EXPECT_EQ(mt.mul, 2 * N * N * N + s2 + 2 * N * N + N);
      EXPECT_EQ(mt.add, 2 * N * N * N + s2 + 3 * N * N - N);
      EXPECT_EQ(mt.div, N * (N - 1) / 2 + 2 * N * N + N);
    }
    // MB task space, 3 <= N <= 4 (LuSolver's one-panel loop in the blocked kernel's order,
    // without its 2N^2 products by the unit diagonal's 1 and 2N subtractions of 0):
    // 2N^3 + s2 + 4N^2 + N / 2N^3 + s2 + 7N^2 - 3N.
    if (n >= 3 && n <= 4) {
      const OpCounts mt = law(CountedLaw::mb_task_space, GainPath::diagonal);
      EXPECT_EQ(mt.mul, 2 * N * N * N + s2 + 4 * N * N + N);
      EXPECT_EQ(mt.add, 2 * N * N * N + s2 + 7 * N * N - 3 * N);
      EXPECT_EQ(mt.div, N * (N - 1) / 2 + 3 * N);
    }
  }
}

TEST(OpCountReport, HasEveryLawAndTheChapterColumns) {
  const std::string r = op_count_report();
  for (const char* s : {"### TJ", "### MTJ", "### TMTJ", "### MB (task space)",
                        "### MB (joint space)", "Table 11.1", "3N^2 - 2N", "2N^3 + 7N^2",
                        "| 7 | 63 / 49 |"})
    EXPECT_NE(r.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace tmtj::opcount
