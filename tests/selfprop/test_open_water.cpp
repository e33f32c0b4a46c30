// Open-water models: the embedded B-series table against the shared CSVs and published points,
// the tabulated KP505 curve and its fit, and the inverses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hullopt/selfprop/bseries_table.hpp"
#include "hullopt/selfprop/open_water.hpp"

namespace fs = std::filesystem;
using namespace hullopt::selfprop;

namespace {

const fs::path kShared = fs::path(HULLOPT_SHARED_DIR) / "reference";

std::vector<std::vector<double>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

template <std::size_t N>
void compare_table(const std::array<bseries::Term, N>& table, const fs::path& file, bool has_w) {
  if (!fs::exists(file)) GTEST_SKIP() << file << " not found (../shared/reference is absent)";
  const auto rows = read_rows(file);
  ASSERT_EQ(rows.size(), N) << file;
  for (std::size_t i = 0; i < N; ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1) + " of " + file.filename().string());
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), has_w ? 6u : 5u);
    EXPECT_EQ(table[i].c, r[0]);  // the same decimal, parsed the same way
    EXPECT_EQ(table[i].s, static_cast<int>(r[1]));
    EXPECT_EQ(table[i].t, static_cast<int>(r[2]));
    EXPECT_EQ(table[i].u, static_cast<int>(r[3]));
    EXPECT_EQ(table[i].v, static_cast<int>(r[4]));
    EXPECT_EQ(table[i].w, has_w ? static_cast<int>(r[5]) : 0);
  }
}

}  // namespace

TEST(BSeriesTable, KtMatchesSharedCsvTermByTerm) {
  compare_table(bseries::kKt, kShared / "propeller" / "bseries_kt.csv", false);
}
TEST(BSeriesTable, KqMatchesSharedCsvTermByTerm) {
  compare_table(bseries::kKq, kShared / "propeller" / "bseries_kq.csv", false);
}
TEST(BSeriesTable, DeltaKtMatchesSharedCsvTermByTerm) {
  compare_table(bseries::kDeltaKt, kShared / "propeller" / "bseries_dkt_rn.csv", true);
}
TEST(BSeriesTable, DeltaKqMatchesSharedCsvTermByTerm) {
  compare_table(bseries::kDeltaKq, kShared / "propeller" / "bseries_dkq_rn.csv", true);
}

// K_T points of G. Kuiper (1992), The Wageningen Propeller Series, MARIN publ. 92-001, pp. 111
// and 128, as quoted in the unit tests of sirehna/xdyn (WageningenControlledForceModelTest.cpp);
// two points there with an evident dropped digit are left out.
TEST(BSeries, ReproducesKuiperThrustPoints) {
  struct P {
    int z;
    double ae, pd, j, kt;
  };
  const P pts[] = {
      {6, 0.65, 1.4, 0.0, 0.603363},    {6, 0.65, 1.4, 0.3, 0.544592015},
      {6, 0.65, 1.4, 1.2, 0.161314404}, {6, 0.65, 1.4, 1.4, 0.05281524},
      {2, 0.30, 0.7, 0.0, 0.242745716}, {2, 0.30, 0.7, 0.4, 0.13535988},
      {2, 0.30, 0.7, 0.6, 0.070951181}, {3, 0.40, 0.5, 0.0, 0.188195882},
      {3, 0.40, 0.5, 0.3, 0.104372086},
  };
  for (const P& p : pts) {
    const BSeriesOpenWater b(p.z, p.ae, p.pd);
    EXPECT_NEAR(b.kt(p.j), p.kt, 1e-6)
        << "B" << p.z << "-" << p.ae << " P/D " << p.pd << " J " << p.j;
  }
}

// Torque: Kuiper's chart readings (two digits) quoted in the same file.
TEST(BSeries, ReproducesKuiperTorqueChartReadings) {
  struct P {
    int z;
    double ae, pd, j, kq10;
  };
  const P pts[] = {{2, 0.30, 1.4, 0.8, 0.47}, {3, 0.65, 1.2, 0.7, 0.51}, {3, 0.65, 0.8, 0.3, 0.31},
                   {6, 0.65, 1.2, 0.8, 0.51}, {6, 0.65, 1.4, 0.5, 0.99}, {2, 0.30, 1.2, 1.0, 0.20}};
  for (const P& p : pts) {
    const BSeriesOpenWater b(p.z, p.ae, p.pd);
    EXPECT_NEAR(10.0 * b.kq(p.j), p.kq10, 0.01) << "B" << p.z << "-" << p.ae << " J " << p.j;
  }
}

// The check values of ../shared/reference/propeller/README.md (B4-55, P/D 1.0), computed there
// from the CSVs independently of this code.
TEST(BSeries, ReadmeCheckValuesB455) {
  const BSeriesOpenWater b(4, 0.55, 1.0);
  EXPECT_NEAR(b.kt(0.3), 0.339369, 1e-6);
  EXPECT_NEAR(10 * b.kq(0.6), 0.365689, 1e-6);
  EXPECT_NEAR(b.kt(0.9), 0.088940, 1e-6);
  EXPECT_NEAR(b.j_zero_thrust(), 1.085517, 1e-6);
  EXPECT_NEAR(open_water_efficiency(b, 0.9), 0.7008, 1e-4);
  const BSeriesOpenWater b_rn(4, 0.55, 1.0, 1e7);
  EXPECT_NEAR(b_rn.kt(0.6), 0.224453, 1e-6);
  EXPECT_NEAR(10 * b_rn.kq(0.6), 0.359272, 1e-6);
}

TEST(BSeries, RejectsParticularsOutsideTheSeries) {
  EXPECT_THROW(BSeriesOpenWater(8, 0.5, 1.0), PropellerError);
  EXPECT_THROW(BSeriesOpenWater(4, 0.2, 1.0), PropellerError);
  EXPECT_THROW(BSeriesOpenWater(4, 0.5, 1.6), PropellerError);
  try {
    (void)BSeriesOpenWater(4, 0.5, 0.3);
    FAIL();
  } catch (const PropellerError& e) {
    EXPECT_NE(std::string(e.what()).find("P/D"), std::string::npos) << e.what();
  }
}

TEST(OpenWater, InversesRoundTrip) {
  const BSeriesOpenWater b(4, 0.431, 0.7212);
  for (double j : {0.1, 0.3, 0.45, 0.6}) {
    EXPECT_NEAR(j_from_kt(b, b.kt(j)), j, 1e-10);
    EXPECT_NEAR(j_from_kt_over_j2(b, b.kt(j) / (j * j)), j, 1e-10);
  }
  EXPECT_THROW((void)j_from_kt(b, 1.0), PropellerError);
  EXPECT_THROW((void)j_from_kt(b, -0.1), PropellerError);
  EXPECT_THROW((void)j_from_kt_over_j2(b, 0.0), PropellerError);
}

TEST(TabulatedOpenWater, Kp505QuarticFitFollowsTheTable) {
  const fs::path file = kShared / "benchmarks" / "kp505_open_water_nmri_simman2008.csv";
  if (!fs::exists(file)) GTEST_SKIP() << file << " not found (../shared/reference is absent)";
  const TabulatedOpenWater t = read_open_water_csv(file);  // degree 4
  ASSERT_EQ(t.points().size(), 22u);
  // The 10KQ column is read as K_Q.
  EXPECT_DOUBLE_EQ(t.points().front().kq, 0.07517);
  // A smooth quartic follows the measured points to about the table's own scatter (the two rows
  // at J = 0.7 differ by 0.0012 in K_T). Measured: K_T rms 0.00146, max 0.00283; K_Q rms
  // 0.000129, max 0.000265 (a cubic leaves 0.0034 / 0.0070 in K_T).
  EXPECT_LT(t.kt_rms_residual(), 2e-3);
  EXPECT_LT(t.kq_rms_residual(), 2e-4);
  EXPECT_LT(t.kt_max_residual(), 3.5e-3);
  EXPECT_LT(t.kq_max_residual(), 4e-4);
  // Near the KCS self-propulsion point (paper Table II: J 0.728, K_T 0.170, 10K_Q 0.288).
  EXPECT_NEAR(t.kt(0.75), 0.1688, 3e-3);
  EXPECT_NEAR(10 * t.kq(0.75), 0.3172, 3e-2);
  // Zero thrust between the last two rows (J = 1.0: +0.0293, J = 1.05: -0.0033).
  EXPECT_GT(t.j_zero_thrust(), 1.0);
  EXPECT_LT(t.j_zero_thrust(), 1.06);
}

TEST(TabulatedOpenWater, ExactForAPolynomialTable) {
  std::vector<TabulatedOpenWater::Point> pts;
  for (int i = 0; i <= 10; ++i) {
    const double j = 0.1 * i;
    pts.push_back({j, 0.3 - 0.25 * j - 0.1 * j * j, 0.03 - 0.02 * j});
  }
  const TabulatedOpenWater t(pts, 2, "quadratic");
  EXPECT_NEAR(t.kt(0.55), 0.3 - 0.25 * 0.55 - 0.1 * 0.55 * 0.55, 1e-12);
  EXPECT_NEAR(t.kq(0.55), 0.03 - 0.02 * 0.55, 1e-12);
  EXPECT_LT(t.kt_rms_residual(), 1e-12);
  EXPECT_THROW(
      TabulatedOpenWater(std::vector<TabulatedOpenWater::Point>(pts.begin(), pts.begin() + 2), 2,
                         "short"),
      PropellerError);
}

TEST(TabulatedOpenWater, CsvErrorsNameFileAndLine) {
  const fs::path dir = fs::path(HULLOPT_BINARY_DIR) / "test_selfprop_ow";
  fs::create_directories(dir);
  {
    std::ofstream(dir / "bad_header.csv") << "a,b,c\n0,1,2\n";
    std::ofstream(dir / "bad_number.csv") << "# c\nJ,KT,KQ\n0,0.3,0.03\n0.1,x,0.02\n";
  }
  try {
    (void)read_open_water_csv(dir / "bad_header.csv");
    FAIL();
  } catch (const PropellerError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_header.csv:1"), std::string::npos) << e.what();
  }
  try {
    (void)read_open_water_csv(dir / "bad_number.csv");
    FAIL();
  } catch (const PropellerError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_number.csv:4"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_open_water_csv(dir / "missing.csv"), PropellerError);
}
