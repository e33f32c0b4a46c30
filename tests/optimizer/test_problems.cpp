#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hullopt/optimizer/evaluation.hpp"
#include "hullopt/optimizer/test_problems.hpp"

using namespace hullopt::opt;

namespace {
Outcome at(const Problem& p, const Vec& x) {
  return p.evaluate(x, EvalContext{});
}
}  // namespace

TEST(TestProblems, ZdtClosedForms) {
  Vec x(30, 0.0);
  x[0] = 0.25;
  auto o = at(make_test_problem("zdt1"), x);
  EXPECT_DOUBLE_EQ(o.f[0], 0.25);
  EXPECT_DOUBLE_EQ(o.f[1], 0.5);  // g = 1: 1 - sqrt(0.25)
  o = at(make_test_problem("zdt2"), x);
  EXPECT_DOUBLE_EQ(o.f[1], 1.0 - 0.0625);
  x[0] = 0.5;
  o = at(make_test_problem("zdt3"), x);
  EXPECT_NEAR(o.f[1], 1.0 - std::sqrt(0.5), 1e-15);  // sin(5 pi) = 0
  // g of ZDT1 with all x_i = 1 (i >= 2) is 10.
  Vec ones(30, 1.0);
  ones[0] = 0.0;
  EXPECT_DOUBLE_EQ(at(make_test_problem("zdt1"), ones).f[1], 10.0);
  // ZDT4: g = 1 at x_i = 0; ZDT6: f1 = 1 at x1 = 0 and g = 1, so f2 = 0.
  Vec z(10, 0.0);
  z[0] = 0.36;
  EXPECT_NEAR(at(make_test_problem("zdt4"), z).f[1], 1.0 - 0.6, 1e-12);
  z[0] = 0.0;
  const auto o6 = at(make_test_problem("zdt6"), z);
  EXPECT_DOUBLE_EQ(o6.f[0], 1.0);
  EXPECT_DOUBLE_EQ(o6.f[1], 0.0);
}

TEST(TestProblems, PaperT1AndT6) {
  const auto t1 = make_test_problem("t1");
  EXPECT_EQ(t1.dim(), 2u);
  // Eq. 8 with N = 2: H = 1 + 9 x2.
  const auto o = at(t1, {0.09, 0.5});
  EXPECT_NEAR(o.f[1], 5.5 * (1.0 - std::sqrt(0.09 / 5.5)), 1e-14);
  EXPECT_EQ(make_test_problem("t6").dim(), 30u);
  EXPECT_THROW(make_test_problem("t1", 3), std::invalid_argument);
}

TEST(TestProblems, ConstrainedClosedForms) {
  const auto bk = at(make_test_problem("binh-korn"), {0, 0});
  EXPECT_DOUBLE_EQ(bk.f[0], 0.0);
  EXPECT_DOUBLE_EQ(bk.f[1], 50.0);
  EXPECT_DOUBLE_EQ(bk.g[0], 0.0);           // on the circle (x-5)^2 + y^2 = 25
  EXPECT_DOUBLE_EQ(bk.g[1], 7.7 - 64 - 9);  // well outside the second circle
  // OSY's extreme point x = (5,1,5,0,5,0): f = (-274, 76), every constraint met (four active).
  const auto osy = at(make_test_problem("osy"), {5, 1, 5, 0, 5, 0});
  EXPECT_DOUBLE_EQ(osy.f[0], -274.0);
  EXPECT_DOUBLE_EQ(osy.f[1], 76.0);
  for (double g : osy.g) EXPECT_LE(g, 0.0);
  // Tanaka at x = y: atan(1) = pi/4, so C1 = 2x^2 - 1 - 0.1 cos(4 pi) = 0 at x^2 = 0.55.
  const double a = std::sqrt(1.1 / 2.0);
  EXPECT_NEAR(at(make_test_problem("tanaka"), {a, a}).g[0], 0.0, 1e-14);
}

TEST(TestProblems, SingleObjectiveKnownOptima) {
  // HS71: f* = 17.0140173 at x* = (1, 4.742999637, 3.821149984, 1.379408291).
  const auto hs = at(make_test_problem("hs71"), {1.0, 4.742999637, 3.821149984, 1.379408291});
  EXPECT_NEAR(hs.f[0], 17.0140173, 1e-6);
  EXPECT_NEAR(hs.g[0], 0.0, 1e-5);
  EXPECT_NEAR(hs.h[0], 0.0, 1e-5);
  EXPECT_DOUBLE_EQ(at(make_test_problem("rosenbrock", 5), Vec(5, 1.0)).f[0], 0.0);
  EXPECT_DOUBLE_EQ(at(make_test_problem("rosenbrock", 2), {0, 0}).f[0], 1.0);
  const auto rc = at(make_test_problem("rosenbrock-c"), {1, 1});
  EXPECT_DOUBLE_EQ(rc.f[0], 0.0);
  EXPECT_DOUBLE_EQ(rc.g[0], 0.0);  // the disk constraint is active at the optimum
}

TEST(TestProblems, BadNamesAndSizesAreErrorsNamingThem) {
  try {
    make_test_problem("zdt9");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zdt9"), std::string::npos);
  }
  EXPECT_THROW(make_test_problem("hs71", 3), std::invalid_argument);
  EXPECT_THROW(make_test_problem("zdt1", 1), std::invalid_argument);
  for (const auto& n : test_problem_names()) EXPECT_NO_THROW(validate(make_test_problem(n))) << n;
}

TEST(TestProblems, ValidateNamesTheFault) {
  Problem p = make_test_problem("zdt1", 2);
  p.lower[1] = 2.0;
  try {
    validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("variable 1"), std::string::npos);
  }
}

TEST(TestProblems, CheckOutcome) {
  const auto p = make_test_problem("zdt1", 2);
  EXPECT_EQ(check_outcome(p, Outcome{{1, 2}, {}, {}, {}}), "");
  EXPECT_NE(check_outcome(p, Outcome{{1}, {}, {}, {}}).find("objectives"), std::string::npos);
  EXPECT_NE(check_outcome(p, Outcome{{1, std::nan("")}, {}, {}, {}}).find("non-finite objective 1"),
            std::string::npos);
}
