// Bad input: each gives an iges::Error whose one-line message names the file and the problem.
#include <gtest/gtest.h>

#include <GC_MakeSegment.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IGESControl_Writer.hxx>

#include <cstdio>

#include "hullopt/iges/iges.hpp"
#include "iges_test_support.hpp"

namespace {

namespace iges = hullopt::iges;
namespace nurbs = hullopt::nurbs;
namespace ht = hullopt::testing;

// Reads `file`, expects iges::Error with one line that names the file and contains `problem`.
void expect_error(const std::filesystem::path& file, const std::string& problem) {
  try {
    iges::read_iges(file);
    ADD_FAILURE() << "no error for " << file;
  } catch (const iges::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind(file.string(), 0), 0u) << "message does not start with the file: " << what;
    EXPECT_NE(what.find(problem), std::string::npos) << "expected '" << problem << "' in: " << what;
    EXPECT_NE(what.find("; "), std::string::npos) << "no advice in: " << what;
  }
}

std::filesystem::path small_file() {
  std::mt19937 rng(11);
  const auto file = ht::temp_dir() / "small.igs";
  iges::write_iges(file, {ht::trimmed_patch(rng, true)}, ht::in_unit(iges::Unit::millimetre));
  return file;
}

TEST(IgesBadInput, MissingFile) {
  expect_error(ht::temp_dir() / "no_such_hull.igs", "no such file");
}

TEST(IgesBadInput, Directory) {
  expect_error(ht::temp_dir(), "directory");
}

TEST(IgesBadInput, EmptyFile) {
  const auto file = ht::temp_dir() / "empty.igs";
  ht::spit(file, "");
  expect_error(file, "empty");
}

TEST(IgesBadInput, TextFile) {
  const auto file = ht::temp_dir() / "notes.igs";
  ht::spit(file, "This is a text file that someone renamed to .igs.\nSecond line.\n");
  expect_error(file, "not an IGES file");
}

TEST(IgesBadInput, TruncatedFile) {
  const std::string bytes = ht::slurp(small_file());
  const auto file = ht::temp_dir() / "truncated.igs";
  ht::spit(file, bytes.substr(0, bytes.size() / 2));
  expect_error(file, "truncated");
  // Cut at a line boundary too: no terminate section.
  const size_t cut = bytes.rfind('\n', bytes.size() * 3 / 4);
  ht::spit(file, bytes.substr(0, cut + 1));
  expect_error(file, "truncated");
}

TEST(IgesBadInput, CorruptCount) {
  std::string bytes = ht::slurp(small_file());
  // The 128's first count (K1) becomes much larger than the data behind it.
  const size_t at = bytes.find("128,");
  ASSERT_NE(at, std::string::npos);
  const size_t comma = bytes.find(',', at + 4);
  bytes = bytes.substr(0, at + 4) + "9" + bytes.substr(comma);
  const auto file = ht::temp_dir() / "bad_count.igs";
  ht::spit(file, bytes);
  expect_error(file, "corrupt");
}

// One fixed-format record: 72 columns of data, the section letter, a 7-digit sequence number.
std::string record(const std::string& data, char section, int seq) {
  std::string line = data;
  line.resize(72, ' ');
  char number[8];
  std::snprintf(number, sizeof number, "%7d", seq);
  return line + section + number + "\n";
}

std::string directory_entry(int type, int param, int de, int lines) {
  char a[81], b[81];
  std::snprintf(a, sizeof a, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", type, param, 0, 0, 0, 0, 0, 0,
                "00000000");
  std::snprintf(b, sizeof b, "%8d%8d%8d%8d%8d%8s%8s%8s%8d", type, 0, 0, lines, 0, "", "", "", 0);
  return record(a, 'D', de) + record(b, 'D', de + 1);
}

std::string param_record(const std::string& data, int de, int seq) {
  std::string line = data;
  line.resize(64, ' ');
  char back[9];
  std::snprintf(back, sizeof back, "%8d", de);
  return record(line + back, 'P', seq);
}

TEST(IgesBadInput, OnlyPointsAndLines) {
  // A point (116) and a line (110), in millimetres: valid IGES without any surface.
  std::string text = record("hullopt test: wireframe only", 'S', 1);
  text += record(",,4Htest,8Hwire.igs,4Htest,4Htest,32,38,6,308,15,4Htest,1.,2,2HMM,1,", 'G', 1);
  text += record("0.,13H261213.120000,1.E-07,10.,4Hroot,,11,0,13H261213.120000;", 'G', 2);
  text += directory_entry(116, 1, 1, 1) + directory_entry(110, 2, 3, 1);
  text += param_record("116,1.,2.,3.,0;", 1, 1) + param_record("110,0.,0.,0.,10.,0.,0.;", 3, 2);
  text += record("S      1G      2D      4P      2", 'T', 1);
  const auto file = ht::temp_dir() / "wireframe.igs";
  ht::spit(file, text);
  expect_error(file, "no surface");

  // The same idea written by OCCT: a line segment only.
  const auto occt_file = ht::temp_dir() / "occt_wire.igs";
  ht::occt_units("MM");
  IGESControl_Writer writer("MM", 0);
  writer.AddGeom(GC_MakeSegment(gp_Pnt(0, 0, 0), gp_Pnt(10, 0, 0)).Value());
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write(occt_file.string().c_str()));
  expect_error(occt_file, "no surface");
}

TEST(IgesBadInput, WriteIntoMissingFolder) {
  std::mt19937 rng(3);
  nurbs::Patch p;
  p.surface = ht::random_surface(rng);
  const auto file = ht::temp_dir() / "no" / "such" / "folder" / "out.igs";
  try {
    iges::write_iges(file, {p});
    ADD_FAILURE() << "no error";
  } catch (const iges::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string(), 0), 0u) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
