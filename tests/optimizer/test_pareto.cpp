#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hullopt/optimizer/algorithm.hpp"
#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/test_problems.hpp"
#include "test_support.hpp"

using namespace hullopt::opt;

TEST(Pareto, Dominates) {
  EXPECT_TRUE(dominates({1, 2}, {1, 3}));
  EXPECT_TRUE(dominates({0, 0}, {1, 1}));
  EXPECT_FALSE(dominates({1, 2}, {1, 2}));
  EXPECT_FALSE(dominates({1, 3}, {2, 2}));
}

TEST(Pareto, ConstrainedDomination) {
  EXPECT_TRUE(constrained_dominates({9, 9}, 0.0, {0, 0}, 0.1));   // feasible beats infeasible
  EXPECT_TRUE(constrained_dominates({9, 9}, 0.1, {0, 0}, 0.2));   // smaller violation wins
  EXPECT_FALSE(constrained_dominates({1, 3}, 0.0, {2, 2}, 0.0));  // plain domination
}

TEST(Pareto, NonDominatedSortByHand) {
  const std::vector<Vec> f = {{1, 4}, {2, 2}, {4, 1}, {3, 3}, {5, 5}, {3, 4}};
  const auto fronts = non_dominated_sort(f);
  ASSERT_EQ(fronts.size(), 4u);
  EXPECT_EQ(fronts[0], (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(fronts[1], (std::vector<std::size_t>{3}));
  EXPECT_EQ(fronts[2], (std::vector<std::size_t>{5}));
  EXPECT_EQ(fronts[3], (std::vector<std::size_t>{4}));
}

TEST(Pareto, ConstrainedSortPutsFeasibleFirst) {
  const std::vector<Vec> f = {{0, 0}, {1, 1}, {2, 2}};
  const auto fronts = non_dominated_sort(f, {0.5, 0.0, 0.0});
  ASSERT_EQ(fronts.size(), 3u);
  EXPECT_EQ(fronts[0], (std::vector<std::size_t>{1}));
  EXPECT_EQ(fronts[2], (std::vector<std::size_t>{0}));
  EXPECT_THROW(non_dominated_sort(f, {0.0}), std::invalid_argument);
}

TEST(Pareto, CrowdingDistanceByHand) {
  const std::vector<Vec> f = {{0, 1}, {0.25, 0.5}, {0.5, 0.25}, {1, 0}};
  const auto d = crowding_distance(f, {0, 1, 2, 3});
  EXPECT_TRUE(std::isinf(d[0]));
  EXPECT_TRUE(std::isinf(d[3]));
  EXPECT_DOUBLE_EQ(d[1], 0.5 + 0.75);
  EXPECT_DOUBLE_EQ(d[2], 0.75 + 0.5);
}

TEST(Pareto, Hypervolume2dByHand) {
  const std::vector<Vec> pts = {{1, 3}, {2, 2}, {3, 1}, {3.5, 3.5}, {5, 0}};
  // Three unit steps: 9 cells of [1,4]^2 minus the 3 undominated ones; (5,0) is outside the box.
  EXPECT_DOUBLE_EQ(hypervolume_2d(pts, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume(pts, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume_2d({}, {4, 4}), 0.0);
}

TEST(Pareto, Hypervolume3dByHand) {
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 0}}, {1, 2, 3}), 6.0);
  // Boxes 2*2*1 and 1*1*2 overlap in the unit cube [1,2]^3.
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 1}, {1, 1, 0}}, {2, 2, 2}), 5.0);
  // A dominated point adds nothing.
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 1}, {1, 1, 0}, {1.5, 1.5, 1.5}}, {2, 2, 2}), 5.0);
  // 4-D: one point at the origin and a unit reference is the unit hypercube.
  EXPECT_DOUBLE_EQ(hypervolume({{0, 0, 0, 0}}, {1, 1, 1, 1}), 1.0);
  EXPECT_THROW(hypervolume({{0, 0}}, {1, 1, 1}), std::invalid_argument);
}

TEST(Pareto, HypervolumeOfTrueFrontsMatchesPhysicsReference) {
  // physics.md §10: 0.876667 (= 1.21 - 1/3), 1.331763, 0.507878 for the true fronts. A million
  // points leave a sampling error below 1e-6; the references are rounded to 6 decimals.
  const Vec ref = {1.1, 1.1};
  EXPECT_NEAR(hypervolume_2d(analytic_front("zdt1", 1000000), ref), 1.21 - 1.0 / 3.0, 1.5e-6);
  EXPECT_NEAR(hypervolume_2d(analytic_front("zdt3", 1000000), ref), 1.331763, 1.5e-6);
  EXPECT_NEAR(hypervolume_2d(analytic_front("zdt6", 1000000), ref), 0.507878, 1.5e-6);
}

TEST(Pareto, HypervolumeOfSharedReferenceSets) {
  for (const auto& [name, hv] :
       {std::pair<std::string, double>{"ZDT1", 0.876160}, {"ZDT3", 1.331525}, {"ZDT6", 0.507546}}) {
    const auto front = support::reference_front(name);
    HULLOPT_REQUIRE_FRONT(front, name);
    EXPECT_NEAR(hypervolume_2d(front, {1.1, 1.1}), hv, 1e-6) << name;
  }
}

TEST(Pareto, IgdByHand) {
  // One point (0,1) against reference {(0,1),(1,0)}: distances 0 and sqrt(2).
  EXPECT_DOUBLE_EQ(igd({{0, 1}}, {{0, 1}, {1, 0}}), std::sqrt(2.0) / 2.0);
  EXPECT_DOUBLE_EQ(igd({{0, 1}, {1, 0}}, {{0, 1}, {1, 0}}), 0.0);
  EXPECT_THROW(igd({{0, 1}}, {}), std::invalid_argument);
}

TEST(Pareto, AnalyticFrontsAgreeWithSharedReference) {
  for (const auto& [ours, theirs] :
       {std::pair<std::string, std::string>{"zdt1", "ZDT1"}, {"zdt3", "ZDT3"}, {"zdt6", "ZDT6"}}) {
    const auto front = support::reference_front(theirs);
    HULLOPT_REQUIRE_FRONT(front, theirs);
    EXPECT_LT(igd(analytic_front(ours, 5000), front), 2e-3) << ours;
    EXPECT_LT(igd(front, analytic_front(ours, 5000)), 2e-3) << ours;
  }
}

TEST(Pareto, DecisionPicks) {
  const std::vector<Vec> front = {{0, 10}, {4, 4}, {10, 0}};
  EXPECT_EQ(pick_nearest_utopia(front), 1u);
  EXPECT_EQ(pick_weighted(front, {1, 0}), 0u);
  EXPECT_EQ(pick_weighted(front, {0, 1}), 2u);
  EXPECT_EQ(pick_weighted(front, {1, 1}), 1u);  // 0.8 against 1 and 1
  EXPECT_THROW(pick_weighted(front, {1}), std::invalid_argument);
  EXPECT_THROW(pick_nearest_utopia({}), std::invalid_argument);
}

TEST(Pareto, NonDominatedKeepsOneOfDuplicates) {
  EXPECT_EQ(non_dominated({{1, 2}, {1, 2}, {2, 1}, {3, 3}}), (std::vector<std::size_t>{0, 2}));
}

TEST(Pareto, ArchiveKeepsExactlyTheNonDominatedFeasibleDesigns) {
  // The archive's sorted two-objective fast path and the general path against a brute-force
  // filter of the same points (coarse grid values, so that ties and duplicates occur).
  for (std::size_t m : {2u, 3u}) {
    std::mt19937_64 g(m);
    std::vector<Individual> archive;
    std::vector<Vec> all;
    for (int i = 0; i < 3000; ++i) {
      Individual ind;
      for (std::size_t k = 0; k < m; ++k) ind.f.push_back(static_cast<double>(g() % 200) / 10.0);
      ind.cv = (g() % 10 == 0) ? 1.0 : 0.0;
      if (ind.cv == 0.0) all.push_back(ind.f);
      update_archive(archive, ind);
    }
    std::vector<Vec> want;
    for (std::size_t i : non_dominated(all)) want.push_back(all[i]);
    std::vector<Vec> got;
    for (const auto& a : archive) got.push_back(a.f);
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want) << m << " objectives";
  }
}
