// hullopt grid: the JSON report parses, a passing grid is written, bad input exits 2 with a
// message.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CliRun {
  int status;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(HULLOPT_BINARY_DIR) + "/bin/hullopt " + args + " 2>/dev/null";
  CliRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = p ? pclose(p) : -1;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string tanker = std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/tanker_v.igs";

}  // namespace

TEST(GridCli, ReportJsonParsesAndTheGridIsWritten) {
  const auto file = std::filesystem::temp_directory_path() / "hullopt_cli_grid.vts";
  const CliRun r = run("grid " + tanker + " --level coarse --report --json -o " + file.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"cells", "min_jacobian", "max_wall_angle_deg", "max_expansion_ratio", "passed"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_GT(j["min_jacobian"].get<double>(), 0.0);
  EXPECT_FALSE(j["expansion_relaxed"].get<bool>());  // it passes as marched
  EXPECT_TRUE(std::filesystem::exists(file));
  // The relaxation switched off: the same grid (the parent never needs it).
  const auto off = std::filesystem::temp_directory_path() / "hullopt_cli_grid_norelax.vts";
  ASSERT_EQ(
      run("grid " + tanker + " --level coarse --no-expansion-relaxation -o " + off.string()).status,
      0);
  auto bytes = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(off), bytes(file));
  std::filesystem::remove(file);
  std::filesystem::remove(off);
}

TEST(GridCli, BadInputExitsTwo) {
  EXPECT_EQ(run("grid /nonexistent/hull.igs -o /tmp/x.vts").status, 2);
  EXPECT_EQ(run("grid " + tanker + " --cells 10 -o /tmp/x.vts").status, 2);
  EXPECT_EQ(run("grid " + tanker + " --prop 1,2 -o /tmp/x.vts").status, 2);
  EXPECT_EQ(run("grid " + tanker).status, 2);  // neither -o nor --report
}

TEST(GridCli, PictureWritesTheThreeSvgsAndNeedsNoGridFile) {
  const auto dir = std::filesystem::temp_directory_path() / "hullopt_cli_grid_pictures";
  std::filesystem::remove_all(dir);
  const CliRun r = run("grid " + tanker + " --level coarse --picture " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* name : {"surface.svg", "cut_midship.svg", "cut_propeller.svg"}) {
    std::ifstream in(dir / name);
    const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(s.rfind("<?xml", 0), 0u) << name;
    EXPECT_NE(s.find("level coarse · 57 × 34 × 37 = 71706 cells"), std::string::npos) << name;
    EXPECT_NE(s.find("</svg>"), std::string::npos) << name;
  }
  EXPECT_EQ(run("grid " + tanker + " --level coarse --picture /proc/no/such/folder").status, 2);
  EXPECT_NE(
      run("grid " + tanker + " --level coarse --picture " + dir.string() + " --picture-every 0")
          .status,
      0);  // CLI11's own validation exit code
  std::filesystem::remove_all(dir);
}
