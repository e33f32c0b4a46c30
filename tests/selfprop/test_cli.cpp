// `hullopt selfprop`: bad input gets a clear message and exit status 2 (the full runs are in
// bench/selfprop: a hull case takes minutes).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "run_hullopt.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kExe = fs::path(HULLOPT_BINARY_DIR) / "bin" / "hullopt";

struct CliRun {
  int rc = -1;
  std::string out;  // standard output and error together
};

CliRun run_cli(const std::string& args) {
  const auto r = hullopt::test::run_hullopt("selfprop " + args);
  return {r.code, r.out + r.err};
}

#define REQUIRE_EXE() \
  if (!fs::exists(kExe)) GTEST_SKIP() << kExe << " not built"

const fs::path kDir = fs::path(HULLOPT_BINARY_DIR) / "test_selfprop_cli_out";

}  // namespace

TEST(SelfpropCli, MissingInputNamesIt) {
  REQUIRE_EXE();
  const CliRun r = run_cli("/nonexistent/hull.igs --rn 3.11e6 -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/hull.igs does not exist"), std::string::npos) << r.out;
}

TEST(SelfpropCli, BadPropellerFileNamesFileAndKey) {
  REQUIRE_EXE();
  fs::create_directories(kDir);
  std::ofstream(kDir / "grid.xyz") << "1\n2 2 2\n";
  std::ofstream(kDir / "bad.toml") << "[geometry]\ndiameter = 0.2\n";
  const CliRun r = run_cli((kDir / "grid.xyz").string() + " --rn 3.11e6 --propeller " +
                           (kDir / "bad.toml").string() + " -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("bad.toml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("geometry.centre"), std::string::npos) << r.out;
}

TEST(SelfpropCli, BadNumbersAreRejected) {
  REQUIRE_EXE();
  fs::create_directories(kDir);
  std::ofstream(kDir / "grid.xyz") << "1\n2 2 2\n";
  CliRun r = run_cli((kDir / "grid.xyz").string() + " --rn -5 -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--rn"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() + " --rn 1e6 --delta-cf lots -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--delta-cf"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() + " --rn 1e6 --scale 0.5 -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--scale"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() + " --rn 1e6 --load-relaxation 0 -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("--load-relaxation"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() + " --rn 1e6 -o " + kDir.string());
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("Plot3D"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() + " --rn 1e6 --propeller-model vortex -o " +
              kDir.string());
  EXPECT_NE(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("--propeller-model"), std::string::npos) << r.out;
  r = run_cli((kDir / "grid.xyz").string() +
              " --rn 1e6 --propeller-model interactive --propeller-induction lattice -o " +
              kDir.string());
  EXPECT_NE(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("--propeller-induction"), std::string::npos) << r.out;
}
