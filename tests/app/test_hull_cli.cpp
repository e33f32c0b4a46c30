// The hull commands end to end: JSON keys, round trip of generated parents through IGES, meshes,
// and one-line errors with a non-zero exit for bad input.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "run_hullopt.hpp"

namespace fs = std::filesystem;

namespace {

using hullopt::test::CommandResult;

CommandResult run(const std::string& args) {
  return hullopt::test::run_hullopt(args);
}

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "hullopt_test_hull_cli";
  fs::create_directories(dir);
  return dir / name;
}

std::string example(const char* name) {
  return std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/" + name;
}

}  // namespace

TEST(HullCli, Version) {
  const CommandResult r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("hullopt "), std::string::npos) << r.out << r.err;
}

TEST(HullCli, InfoJsonHasTheDocumentedKeys) {
  const CommandResult r = run("hull info " + example("tanker_v.igs") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object, nothing else
  for (const char* key : {"lpp", "beam", "draft", "volume", "wetted_surface", "lcb", "cb", "cm",
                          "cp", "cwp", "cp_aft", "cp_fwd", "patches"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["lpp"].get<double>(), 4.0, 1e-9);  // from the file's ship-frame record
  EXPECT_NEAR(j["cb"].get<double>(),
              j["volume"].get<double>() /
                  (j["lpp"].get<double>() * j["beam"].get<double>() * j["draft"].get<double>()),
              1e-12);
}

// Also: the committed parents are what the generator makes now (regenerate them when it changes).
TEST(HullCli, GenerateThenReadBackGivesTheSameHydrostatics) {
  for (const char* stern : {"V", "U"}) {
    SCOPED_TRACE(stern);
    const std::string lower = stern[0] == 'V' ? "v" : "u";
    const fs::path file = temp(lower + ".igs");
    ASSERT_EQ(run(std::string("hull generate --stern ") + stern + " -o " + file.string()).code, 0);
    const auto a = nlohmann::json::parse(run("hull info " + file.string() + " --json").out);
    const auto b = nlohmann::json::parse(
        run("hull info " + example(("tanker_" + lower + ".igs").c_str()) + " --json").out);
    for (const char* key : {"volume", "wetted_surface", "lcb", "cp_aft"})
      EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(), 1e-9) << key;
  }
}

// Two hulls exported with an Lpp that has no short decimal form read back with bit-equal Lpp, so
// they blend without --lpp (the ship-frame record keeps full precision).
TEST(HullCli, ExportedLppRoundTripsExactlySoExportsBlend) {
  const std::string lpp = "5.5172358620689655";  // KVLCC2's 320 m / 58
  const fs::path v = temp("lpp_v.igs"), u = temp("lpp_u.igs"), mid = temp("lpp_mid.igs");
  ASSERT_EQ(run("hull generate --stern V --lpp " + lpp + " -o " + v.string()).code, 0);
  ASSERT_EQ(run("hull generate --stern U --lpp " + lpp + " -o " + u.string()).code, 0);
  const auto info = nlohmann::json::parse(run("hull info " + v.string() + " --json").out);
  EXPECT_EQ(info["lpp"].get<double>(), std::stod(lpp));
  const auto m =
      run("hull modify " + v.string() + " " + u.string() + " --T 0.5 -o " + mid.string());
  EXPECT_EQ(m.code, 0) << m.all();
}

TEST(HullCli, ExportsMeshesAndIges) {
  for (const char* ext : {".stl", ".obj", ".ply", ".glb", ".igs"}) {
    const fs::path out = temp(std::string("v") + ext);
    fs::remove(out);
    const CommandResult r = run("hull export " + example("tanker_v.igs") + " -o " + out.string());
    EXPECT_EQ(r.code, 0) << ext << ": " << r.err;
    EXPECT_TRUE(fs::exists(out) && fs::file_size(out) > 1000) << ext;
  }
}

TEST(HullCli, PlotWritesAnSvgBodyPlan) {
  const fs::path out = temp("bodyplan.svg");
  ASSERT_EQ(run("hull plot " + example("tanker_v.igs") + " -o " + out.string()).code, 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

TEST(HullCli, BadInputGivesOneLineErrorsAndNonZeroExit) {
  const fs::path text = temp("not_iges.igs");
  std::ofstream(text) << "hello\n";
  const fs::path truncated = temp("truncated.igs");
  {
    std::ifstream in(example("tanker_v.igs"));
    const std::string all((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(truncated) << all.substr(0, all.size() / 3);
  }
  const struct {
    std::string args, expect;
  } cases[] = {
      {"hull info /nonexistent/hull.igs", "/nonexistent/hull.igs"},
      {"hull info " + text.string(), text.string()},
      {"hull info " + truncated.string(), truncated.string()},
      {"hull info " + example("tanker_v.igs") + " --draft 5", "draft"},
      {"hull info " + example("tanker_v.igs") + " --lpp 400", "Lpp"},
      {"hull info " + example("tanker_v.igs") + " --axes x,x,z", "--axes"},
      {"hull generate --stern W -o " + temp("w.igs").string(), "--stern"},
  };
  for (const auto& c : cases) {
    const CommandResult r = run(c.args);
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args << " printed to stdout: " << r.out;
    // One line from hullopt naming the input (CLI11's own usage errors also name the option).
    const std::string first = r.err.substr(0, r.err.find('\n'));
    EXPECT_NE(first.find(c.expect), std::string::npos) << c.args << " -> " << r.err;
  }
}

TEST(HullCli, ModifyPrintsHydrostaticsAndConstraints) {
  const fs::path out = temp("modified.igs");
  const CommandResult r =
      run("hull modify " + example("tanker_v.igs") + " " + example("tanker_u.igs") +
          " --T 0.5 --dcp 0.5 --dlp -1 --json -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"lpp", "beam", "draft", "volume", "wetted_surface", "lcb", "cb", "cm", "cp", "cwp",
        "cp_aft", "cp_fwd", "patches", "constraints", "volume_ratio"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"displacement", "main_dimensions", "section_order", "feasible"})
    EXPECT_TRUE(j["constraints"].contains(key)) << key;
  EXPECT_NEAR(j["constraints"]["displacement"].get<double>(),
              j["volume_ratio"].get<double>() - 0.998, 1e-12);
  EXPECT_TRUE(j["constraints"]["feasible"].get<bool>());
  // The written hull reads back with the printed hydrostatics.
  const CommandResult info = run("hull info " + out.string() + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const auto ji = nlohmann::json::parse(info.out);
  EXPECT_NEAR(ji["volume"].get<double>(), j["volume"].get<double>(),
              1e-9 * j["volume"].get<double>());
  EXPECT_NEAR(ji["cp_aft"].get<double>(), j["cp_aft"].get<double>(), 1e-9);
  // Shift only, in words.
  const CommandResult text =
      run("hull modify " + example("tanker_v.igs") + " --dcp -1 -o " + out.string());
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("constraints"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("INFEASIBLE"), std::string::npos)
      << text.out;  // ΔCp = -0.01 aft loses ~0.8 % of ∇
}

TEST(HullCli, ModifyRejectsBadDesignsInOneLine) {
  const fs::path out = temp("rejected.igs");
  const CommandResult cross =
      run("hull modify " + example("tanker_v.igs") + " --dcp 1 --dcp-max 0.2 -o " + out.string());
  EXPECT_EQ(cross.code, 2);
  EXPECT_NE(cross.err.find("dCp = 1"), std::string::npos) << cross.err;
  EXPECT_NE(cross.err.find("cross"), std::string::npos) << cross.err;
  const CommandResult no_b =
      run("hull modify " + example("tanker_v.igs") + " --T 0.5 -o " + out.string());
  EXPECT_EQ(no_b.code, 2);
  EXPECT_NE(no_b.err.find("parent B"), std::string::npos) << no_b.err;
  const CommandResult box =
      run("hull modify " + example("tanker_v.igs") + " --dlp 2 -o " + out.string());
  EXPECT_EQ(box.code, 2);
  EXPECT_NE(box.err.find("[-1, 1]"), std::string::npos) << box.err;
}

TEST(HullCli, ModifyShiftsTheTrimmedKvlcc2) {
  const fs::path kvlcc2 = fs::path(HULLOPT_SHARED_DIR) / "reference/hulls/kvlcc2/ship_kvlcc2.igs";
  if (!fs::exists(kvlcc2)) GTEST_SKIP() << "../shared/reference (KVLCC2) is not present";
  const std::string file = kvlcc2.string() + " --draft 0.3586";
  const CommandResult base = run("hull info " + file + " --json");
  ASSERT_EQ(base.code, 0) << base.err;
  const auto j0 = nlohmann::json::parse(base.out);
  const fs::path out = temp("kvlcc2_shifted.igs");
  const CommandResult r = run("hull modify " + file + " --dcp 1 --dlp 1 --json -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j1 = nlohmann::json::parse(r.out);
  // ΔCp = 0.01 and ΔLp = 0.02 measured on the modified trimmed faces; the fore body stays.
  EXPECT_NEAR(j1["cp_aft"].get<double>() - j0["cp_aft"].get<double>(), 0.01, 2e-4);
  EXPECT_NEAR(j1["pmb_fraction_aft"].get<double>() - j0["pmb_fraction_aft"].get<double>(), 0.02,
              2e-3);
  EXPECT_NEAR(j1["cp_fwd"].get<double>(), j0["cp_fwd"].get<double>(), 1e-4);
  EXPECT_TRUE(j1["constraints"]["feasible"].get<bool>());
}
