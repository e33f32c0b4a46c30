// The hull commands end to end: JSON keys, round trip of generated parents through IGES, meshes,
// and one-line errors with a non-zero exit for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int code;
  std::string out;  // standard output
  std::string err;  // standard error
};

CommandResult run(const std::string& args) {
  // Standard error apart, so that JSON on stdout is checked alone (sanitizer builds may add
  // their own report lines to stderr).
  const fs::path err_file = fs::temp_directory_path() / ("hullopt_cli_err_" + std::to_string(getpid()));
  const std::string cmd = std::string(HULLOPT_BINARY_DIR) + "/bin/hullopt " + args + " 2>" + err_file.string();
  CommandResult r{0, {}, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
  r.code = WEXITSTATUS(pclose(pipe));
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(err_file);
  return r;
}

fs::path temp(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "hullopt_test_hull_cli";
  fs::create_directories(dir);
  return dir / name;
}

std::string example(const char* name) { return std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/" + name; }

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
  for (const char* key : {"lpp", "beam", "draft", "volume", "wetted_surface", "lcb", "cb", "cm", "cp", "cwp", "cp_aft",
                          "cp_fwd", "patches"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["lpp"].get<double>(), 4.0, 1e-9);  // from the file's ship-frame record
  EXPECT_NEAR(j["cb"].get<double>(), j["volume"].get<double>() / (j["lpp"].get<double>() * j["beam"].get<double>() *
                                                                    j["draft"].get<double>()), 1e-12);
}

TEST(HullCli, GenerateThenReadBackGivesTheSameHydrostatics) {
  const fs::path file = temp("u.igs");
  ASSERT_EQ(run("hull generate --stern U -o " + file.string()).code, 0);
  const auto a = nlohmann::json::parse(run("hull info " + file.string() + " --json").out);
  const auto b = nlohmann::json::parse(run("hull info " + example("tanker_u.igs") + " --json").out);
  EXPECT_NEAR(a["volume"].get<double>(), b["volume"].get<double>(), 1e-9);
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
