// One design evaluation with every stage on: the V parent on the coarse O-O grid, towed RANS
// (Baldwin-Lomax), self-propulsion with the default B-series propeller, zigzag. The checks are
// identities between the stages' outputs that hold only if each stage handed the next the right
// quantity (force balance, DHP = 2 pi n Q, eta_D = P_E / P_D, the thrust identity), plus bounds
// from published full-hull model data that a wrong sign or unit would break.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "hullopt/study/config.hpp"
#include "hullopt/study/pipeline.hpp"

namespace fs = std::filesystem;
namespace st = hullopt::study;
using json = nlohmann::json;

namespace {

std::string hull(const char* name) {
  return std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/" + name;
}

json read_json(const fs::path& f) {
  std::ifstream in(f);
  return json::parse(in);
}

}  // namespace

TEST(StudyCfd, ParentHullReachesItsSelfPropulsionPointOnTheCoarseGrid) {
  if (st::stage_unavailable("towed")) GTEST_SKIP() << *st::stage_unavailable("towed");
  const auto c =
      st::parse_study("[[parents]]\nname = \"V\"\nfile = \"" + hull("tanker_v.igs") +
                          "\"\n[[parents]]\nname = \"U\"\nfile = \"" + hull("tanker_u.igs") +
                          "\"\n[design]\ndCp = 0.0\ndLp = 0.0\n"
                          "[condition]\nreynolds = 3.11e6\nscale = 80.0\n"
                          "[grid]\nlevel = \"coarse\"\n"
                          "[rans]\nmax_iterations = 900\n"
                          "[objectives]\nminimize = [\"DHP\", \"OSA\"]\n",
                      "/studies/cfd.toml");
  const st::Parents p = st::load_parents(c);
  // One folder per process: two runs of this test at once must not remove each other's files.
  const fs::path dir =
      fs::temp_directory_path() / ("hullopt_test_study_cfd_dhp_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const st::Pipeline pipe(c, p);
  const auto r = pipe.evaluate({0.0, 0.0, 0.0}, dir);
  ASSERT_EQ(r.status, "ok") << r.failed_stage << ": " << r.reason;

  // The limiting streamlines of the report: from x/Lpp 0.6 aft along the hull (the near-wall
  // flow runs downstream on a towed double body), every point on the starboard wall.
  const json surface = read_json(dir / "surface.json");
  ASSERT_TRUE(surface.contains("streamlines"));
  const double lpp = surface.at("lpp").get<double>();
  EXPECT_GE(surface.at("streamlines").size(), 10u);
  for (const auto& line : surface.at("streamlines")) {
    const auto x = line.at("x").get<std::vector<double>>();
    const auto y = line.at("y").get<std::vector<double>>();
    ASSERT_GE(x.size(), 2u);
    EXPECT_NEAR(x.front() / lpp, 0.6, 0.05);
    EXPECT_GT(x.back() / lpp, x.front() / lpp + 0.2);
    for (double v : y) EXPECT_GT(v, -1e-3 * lpp);
  }
  const json grid = read_json(dir / "grid.json");
  EXPECT_TRUE(grid.at("passed").get<bool>());
  EXPECT_GT(grid.at("propeller_disk_cells").get<int>(), 0);
  EXPECT_FALSE(grid.at("expansion_relaxed").get<bool>());  // the parents pass as marched
  EXPECT_FALSE(grid.at("bow_cap_harmonic").get<bool>());
  const json tow = read_json(dir / "forces.json");
  EXPECT_TRUE(tow.at("converged").get<bool>())
      << "towed RANS stopped at " << tow.at("iterations").get<int>();
  const json sp = read_json(dir / "selfprop.json");
  ASSERT_TRUE(sp.at("converged").get<bool>());

  const double rho = sp.at("rho").get<double>(), u = sp.at("speed").get<double>();
  const double n = sp.at("n").get<double>(), d = sp.at("diameter").get<double>();
  const double thrust = sp.at("thrust").get<double>(), torque = sp.at("torque").get<double>();
  const double rt_tow = sp.at("rt_tow").get<double>(), sfc = sp.at("sfc").get<double>();
  const double dhp = r.computed.at("DHP");
  EXPECT_DOUBLE_EQ(u, c.condition.reynolds * c.condition.nu / p.hulls[0].lpp);

  // Ship point: T = R_T(SP) - SFC (the loop's own tolerance is 0.5 % of T).
  EXPECT_NEAR(thrust, sp.at("rt_sp").get<double>() - sfc, 0.01 * thrust);
  // Eq. 19 and the coefficients' definitions.
  EXPECT_NEAR(dhp, 2.0 * std::numbers::pi * n * torque, 1e-9 * dhp);
  EXPECT_NEAR(sp.at("kt").get<double>(), thrust / (rho * n * n * std::pow(d, 4)), 1e-9);
  EXPECT_NEAR(sp.at("kq").get<double>(), torque / (rho * n * n * std::pow(d, 5)), 1e-9);
  // 1 - t from its definition, and eta_D = P_E / P_D with P_E = (R_T(Tow) - SFC) U: this holds
  // only if thrust identity, open-water efficiency and relative-rotative efficiency agree.
  EXPECT_NEAR(r.computed.at("1-t"), (rt_tow - sfc) / thrust, 1e-9);
  EXPECT_NEAR(r.computed.at("eta_D") * dhp, (rt_tow - sfc) * u, 1e-6 * dhp);
  EXPECT_NEAR(r.computed.at("1-wT"), sp.at("J_T").get<double>() * n * d / u, 1e-9);

  // Published model-scale data for full hulls (physics.md §11, paper Table II): 1 + k about 1.2
  // (KVLCC2), 1 - t 0.8-0.85; the thrust must exceed the towed resistance less SFC (t > 0).
  const double form_factor = r.computed.at("form_factor");
  EXPECT_GT(form_factor, 1.05);
  EXPECT_LT(form_factor, 1.6);
  EXPECT_GT(r.computed.at("1-t"), 0.6);
  EXPECT_LT(r.computed.at("1-t"), 1.0);
  EXPECT_GT(r.computed.at("1-wT"), 0.2);
  EXPECT_LT(r.computed.at("1-wT"), 1.0);
  EXPECT_GT(r.computed.at("RT_sp"), rt_tow);  // the propeller sucks on the stern
  EXPECT_GT(r.computed.at("OSA"), 0.0);

  // The report's fields: the wake file's mean is the stage's 1 - w_n, and the surface pressure
  // integrated over the starboard faces (doubled) gives the solver's pressure resistance C_P.
  const json wake = read_json(dir / "wake.json");
  EXPECT_DOUBLE_EQ(wake.at("mean_axial").get<double>(), r.computed.at("1-wn"));
  EXPECT_EQ(wake.at("u").size(),
            static_cast<std::size_t>(wake.at("radial").get<int>() * wake.at("angular").get<int>()));
  const json surf = read_json(dir / "surface.json");
  const auto x = surf.at("x").get<std::vector<double>>(),
             y = surf.at("y").get<std::vector<double>>(),
             z = surf.at("z").get<std::vector<double>>(),
             cp = surf.at("cp").get<std::vector<double>>();
  ASSERT_EQ(x.size(), 4 * cp.size());
  double fx = 0, ny = 0;
  for (std::size_t f = 0; f < cp.size(); ++f) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (std::size_t corner = 0; corner < 4; ++corner) {
      const std::size_t m = 4 * f + corner, k = 4 * f + (corner + 1) % 4;
      a += Eigen::Vector3d(x[m], y[m], z[m]).cross(Eigen::Vector3d(x[k], y[k], z[k]));
    }
    a *= 0.5;
    fx += cp[f] * a.x();
    ny += a.y();
  }
  // Orient the area vectors out of the hull (towards +y on the starboard side).
  const double cp_from_surface = -2.0 * (ny > 0 ? fx : -fx) / tow.at("s0").get<double>();
  EXPECT_NEAR(cp_from_surface, tow.at("cp").get<double>(), 0.15 * tow.at("cp").get<double>());
  fs::remove_all(dir);
}
