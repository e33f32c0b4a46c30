// Ship files: round trip of the built-in ship, base + overrides, the [form] section, and errors
// that name the file, the line and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hullopt/zigzag/kijima.hpp"
#include "hullopt/zigzag/toml_ship.hpp"

using namespace hullopt::zigzag;

namespace {

void expect_error(const std::string& text, const std::string& needle1, const std::string& needle2) {
  try {
    (void)parse_ship_toml(text, "ship.toml");
    FAIL() << "no error for:\n" << text;
  } catch (const ShipFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(needle1), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle2), std::string::npos) << msg;
  }
}

}  // namespace

TEST(ZigzagToml, RoundTripOfTheBuiltInShip) {
  const Ship k = kvlcc2();
  const Ship r = parse_ship_toml(to_toml(k), "kvlcc2.toml");
  EXPECT_EQ(r.name, k.name);
  EXPECT_EQ(r.L, k.L);
  EXPECT_EQ(r.k_zz, k.k_zz);
  EXPECT_EQ(r.hull.N_vvr, k.hull.N_vvr);
  EXPECT_EQ(r.propeller.k2, k.propeller.k2);
  EXPECT_EQ(r.rudder.gamma_pos, k.rudder.gamma_pos);
  EXPECT_EQ(r.approach_speed, k.approach_speed);
  EXPECT_EQ(to_toml(r), to_toml(k));
}

TEST(ZigzagToml, ExampleFileIsTheBuiltInShip) {
  const std::filesystem::path file =
      std::filesystem::path(HULLOPT_SOURCE_DIR) / "examples/ships/kvlcc2.toml";
  const Ship f = read_ship_file(file);
  const Ship k = kvlcc2();
  EXPECT_EQ(f.hull.Y_v, k.hull.Y_v);
  EXPECT_EQ(f.hull.N_R, k.hull.N_R);
  EXPECT_EQ(f.propeller.w_P0, 0.40);
  EXPECT_EQ(f.propeller.k2, -0.1385);
  EXPECT_EQ(f.rudder.l_R, -0.710);
  EXPECT_EQ(f.rudder_rate_deg_s, 15.68);
}

TEST(ZigzagToml, FormExampleFileParses) {
  const Ship s =
      read_ship_file(std::filesystem::path(HULLOPT_SOURCE_DIR) / "examples/ships/tanker_form.toml");
  EXPECT_EQ(s.name, "tanker from particulars (U-shaped stern)");
  EXPECT_EQ(s.L, 7.0);
  EXPECT_GT(s.hull.Y_v, -0.5);
  EXPECT_LT(s.hull.Y_v, -0.3);
  EXPECT_FALSE(s.notes.empty());
}

TEST(ZigzagToml, BaseWithOverrides) {
  const Ship s = parse_ship_toml(
      "name = \"KVLCC2 with CFD wake\"\nbase = \"kvlcc2\"\n[propeller]\nw_P0 = 0.35\nt_P = 0.2\n"
      "[condition]\nU0 = 1.0\n",
      "x.toml");
  EXPECT_EQ(s.name, "KVLCC2 with CFD wake");
  EXPECT_EQ(s.propeller.w_P0, 0.35);
  EXPECT_EQ(s.propeller.t_P, 0.2);
  EXPECT_EQ(s.approach_speed, 1.0);
  EXPECT_EQ(s.hull.Y_v, -0.315);  // untouched
}

TEST(ZigzagToml, FormSectionDerivesTheHull) {
  const Ship s = parse_ship_toml(
      "name = \"tanker\"\n[form]\nL = 7.0\nB = 1.27\nd = 0.46\nCb = 0.8\nCwp = 0.9\n"
      "cp_aft = 0.78\ncwp_aft = 0.85\nCm = 0.998\n",
      "f.toml");
  HullForm f;
  f.L = 7.0;
  f.B = 1.27;
  f.d = 0.46;
  f.Cb = 0.8;
  f.Cwp = 0.9;
  f.cp_aft = 0.78;
  f.cwp_aft = 0.85;
  f.Cm = 0.998;
  const Ship direct = ship_from_hull_form(f, kvlcc2(), "tanker");
  EXPECT_EQ(s.hull.Y_v, direct.hull.Y_v);
  EXPECT_EQ(s.hull.N_v, direct.hull.N_v);
  EXPECT_EQ(s.name, "tanker");
  EXPECT_FALSE(s.notes.empty());
}

TEST(ZigzagToml, ErrorsNameTheKeyAndTheLine) {
  expect_error("base = \"kvlcc2\"\n[hull]\nY_x = 0.1\n", "ship.toml:3", "hull.Y_x");
  expect_error("base = \"kvlcc2\"\n[hull]\nY_v = \"big\"\n", "ship.toml:3", "must be a number");
  expect_error("base = \"kvlcc2\"\n[wind]\nx = 1\n", "ship.toml:2", "unknown key 'wind'");
  expect_error("base = \"titanic\"\n", "ship.toml:1", "unknown ship 'titanic'");
  expect_error("[particulars]\nrho = 1000\nL = 7.0\n", "ship.toml", "missing key 'particulars.B'");
  expect_error("base = \"kvlcc2\"\n[particulars]\nL = -7.0\n", "ship.toml", "L must be positive");
  expect_error("base = \"kvlcc2\"\n[hull\n", "ship.toml:2", "");
  expect_error("[form]\nL = 7\nB = 1.27\nd = 0.46\n", "ship.toml", "form.Cb");
}

TEST(ZigzagToml, MissingFileAndUnknownBuiltin) {
  EXPECT_THROW((void)read_ship_file("/nonexistent/ship.toml"), ShipFileError);
  EXPECT_THROW((void)builtin_ship("kcs"), ShipFileError);
  EXPECT_NO_THROW((void)builtin_ship("kvlcc2"));
}
