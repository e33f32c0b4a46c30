// `hullopt rans`: a small plate grid written as .vts, run as a user would; bad input exits 2 and
// leaves no result behind.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "grids.hpp"
#include "hullopt/rans/vts.hpp"
#include "run_hullopt.hpp"

namespace fs = std::filesystem;
namespace hr = hullopt::rans;

namespace {

const fs::path kExe = fs::path(HULLOPT_BINARY_DIR) / "bin" / "hullopt";

int run_cli(const std::string& args, std::string* out = nullptr) {
  const auto r = hullopt::test::run_hullopt("rans " + args);
  if (out != nullptr) *out = r.out + r.err;
  return r.code;
}

}  // namespace

TEST(RansCli, PlateRunWritesTheResults) {
  if (!fs::exists(kExe)) GTEST_SKIP() << kExe << " not built";
  const fs::path dir = fs::path(HULLOPT_BINARY_DIR) / "test_rans_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  hr::test::PlateSpec ps;
  ps.n_plate = 30;
  ps.n_normal = 24;
  ps.first_z = 3e-4;
  const auto g = hr::test::flat_plate(ps);
  hr::write_grid_vts(g, dir / "plate.vts");
  const auto back = hr::read_grid_vts(dir / "plate.vts");
  ASSERT_EQ(back.points.size(), g.points.size());
  EXPECT_EQ(back.tags, g.tags);
  std::string out;
  const int rc = run_cli((dir / "plate.vts").string() +
                             " --rn 1e5 --model laminar --iterations 400 --threads 1 -o " +
                             (dir / "out").string(),
                         &out);
  ASSERT_EQ(rc, 0) << out;
  for (const char* f : {"forces.json", "residuals.csv", "fields.vts", "wake.csv"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  std::ifstream js(dir / "out" / "forces.json");
  const auto j = nlohmann::json::parse(js);
  for (const char* k : {"ct", "cf", "cp", "iterations", "converged"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["cf"].get<double>() / (1.328 / std::sqrt(1e5)), 1.0, 0.05);
  // The field file reads back as a grid (it carries the tags).
  EXPECT_NO_THROW(hr::read_grid_vts(dir / "out" / "fields.vts"));
  EXPECT_FALSE(j["implicit_symmetry"].get<bool>());  // laminar's default: lagged
  // The automatic pressure relaxation, not needed here: recorded as such, never dropped.
  EXPECT_EQ(j["pressure_relaxation"]["mode"].get<std::string>(), "auto");
  EXPECT_EQ(j["pressure_relaxation"]["final"].get<double>(), 1.0);
  EXPECT_EQ(j["pressure_relaxation"]["dropped_at_iteration"].get<int>(), 0);
  {
    std::ifstream csv(dir / "out" / "residuals.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_NE(header.find(",pressure_relaxation"), std::string::npos) << header;
  }
  // A value given on the command line is used as given.
  ASSERT_EQ(run_cli((dir / "plate.vts").string() +
                        " --rn 1e5 --model laminar --iterations 30 --threads 1 "
                        "--pressure-relaxation 0.7 -o " +
                        (dir / "set").string(),
                    &out),
            0)
      << out;
  {
    std::ifstream jp(dir / "set" / "forces.json");
    const auto jset = nlohmann::json::parse(jp);
    EXPECT_EQ(jset["pressure_relaxation"]["mode"].get<std::string>(), "set");
    EXPECT_EQ(jset["pressure_relaxation"]["final"].get<double>(), 0.7);
    EXPECT_EQ(jset["velocity_relaxation"].get<double>(), 0.8);  // the default, recorded
  }
  // --velocity-relaxation reaches the solver and is recorded.
  ASSERT_EQ(run_cli((dir / "plate.vts").string() +
                        " --rn 1e5 --model laminar --iterations 30 --threads 1 "
                        "--velocity-relaxation 0.6 -o " +
                        (dir / "vrel").string(),
                    &out),
            0)
      << out;
  {
    std::ifstream jp(dir / "vrel" / "forces.json");
    EXPECT_EQ(nlohmann::json::parse(jp)["velocity_relaxation"].get<double>(), 0.6);
  }

  // --implicit-symmetry iterates the symmetry faces differently, to the same discrete solution.
  ASSERT_EQ(run_cli((dir / "plate.vts").string() +
                        " --rn 1e5 --model laminar --iterations 400 --threads 1 "
                        "--implicit-symmetry -o " +
                        (dir / "implicit").string(),
                    &out),
            0)
      << out;
  std::ifstream ji(dir / "implicit" / "forces.json");
  const auto jim = nlohmann::json::parse(ji);
  EXPECT_TRUE(jim["implicit_symmetry"].get<bool>());
  EXPECT_NEAR(jim["cf"].get<double>() / j["cf"].get<double>(), 1.0, 1e-3);

  // k-omega SST from the command line: runs, reports the model, writes k and omega.
  const int rs =
      run_cli((dir / "plate.vts").string() +
                  " --rn 1e6 --model sst --iterations 300 --threads 1 -o " + (dir / "sst").string(),
              &out);
  ASSERT_EQ(rs, 0) << out;
  std::ifstream jss(dir / "sst" / "forces.json");
  const auto js2 = nlohmann::json::parse(jss);
  EXPECT_EQ(js2["model"].get<std::string>(), "sst");
  EXPECT_TRUE(js2["implicit_symmetry"].get<bool>());           // SST's default
  EXPECT_GT(js2["cf"].get<double>(), 1.328 / std::sqrt(1e6));  // turbulent: above laminar
  std::ifstream fv(dir / "sst" / "fields.vts");
  const std::string fields((std::istreambuf_iterator<char>(fv)), std::istreambuf_iterator<char>());
  EXPECT_NE(fields.find("specific_dissipation"), std::string::npos);
}

TEST(RansCli, BadInputExitsTwoAndWritesNothing) {
  if (!fs::exists(kExe)) GTEST_SKIP() << kExe << " not built";
  const fs::path dir = fs::path(HULLOPT_BINARY_DIR) / "test_rans_cli_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string out;
  EXPECT_EQ(run_cli((dir / "missing.vts").string() + " -o " + (dir / "o1").string(), &out), 2)
      << out;
  EXPECT_NE(out.find("missing.vts"), std::string::npos) << out;
  hr::write_grid_vts(hr::test::flat_plate({}), dir / "plate.vts");
  EXPECT_EQ(run_cli((dir / "plate.vts").string() + " --rn -5 -o " + (dir / "o2").string(), &out), 2)
      << out;
  EXPECT_EQ(
      run_cli((dir / "plate.vts").string() + " --iterations 0 -o " + (dir / "o3").string(), &out),
      2)
      << out;
  EXPECT_EQ(
      run_cli((dir / "plate.vts").string() + " --model kepsilon -o " + (dir / "o4").string(), &out),
      2)
      << out;
  EXPECT_EQ(run_cli((dir / "plate.vts").string() + " --pressure-relaxation 1.5 -o " +
                        (dir / "o6").string(),
                    &out),
            2)
      << out;
  EXPECT_NE(out.find("--pressure-relaxation"), std::string::npos) << out;
  EXPECT_EQ(run_cli((dir / "plate.vts").string() + " --velocity-relaxation 1 -o " +
                        (dir / "o6v").string(),
                    &out),
            2)
      << out;
  EXPECT_NE(out.find("--velocity-relaxation"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o6v" / "forces.json"));
  EXPECT_EQ(
      run_cli((dir / "plate.vts").string() + " --model sst --sst-tu 0 -o " + (dir / "o7").string(),
              &out),
      2)
      << out;
  EXPECT_NE(out.find("--sst-tu"), std::string::npos) << out;
  EXPECT_EQ(run_cli((dir / "plate.vts").string() + " --implicit-symmetry --lagged-symmetry -o " +
                        (dir / "o8").string(),
                    &out),
            2)
      << out;
  std::ofstream(dir / "junk.vts")
      << "<VTKFile type=\"StructuredGrid\"><StructuredGrid WholeExtent=\"0 1 0 1 0 1\">";
  EXPECT_EQ(run_cli((dir / "junk.vts").string() + " -o " + (dir / "o5").string(), &out), 2) << out;
  for (const char* o : {"o1", "o2", "o3", "o4", "o5", "o6", "o7", "o8"})
    EXPECT_FALSE(fs::exists(dir / o / "forces.json")) << o;
}
