// The study library: study-file errors (key, file, line), correlation curves against hand-worked
// least squares, and the pipeline's stages on the example parents.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "hullopt/study/config.hpp"
#include "hullopt/study/correlation.hpp"
#include "hullopt/study/pipeline.hpp"

namespace fs = std::filesystem;
namespace st = hullopt::study;

namespace {

const fs::path kFile = "/studies/s.toml";

std::string hull(const char* name) {
  return std::string(HULLOPT_SOURCE_DIR) + "/examples/hulls/" + name;
}

std::string two_parents() {
  return "[[parents]]\nfile = \"" + hull("tanker_v.igs") +
         "\"\nname = \"V\"\n\n[[parents]]\nfile = \"" + hull("tanker_u.igs") + "\"\nname = \"U\"\n";
}

// The message of the StudyError that parsing `text` throws ("" when it parses).
std::string error_of(const std::string& text) {
  try {
    st::parse_study(text, kFile);
  } catch (const st::StudyError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StudyConfig, DefaultsAreThePapersProblem) {
  const auto c = st::parse_study(two_parents(), kFile);
  EXPECT_EQ(c.parents.size(), 2u);
  EXPECT_EQ(c.parents[0].name, "V");
  EXPECT_EQ(c.objectives, (std::vector<std::string>{"DHP", "OSA"}));
  ASSERT_EQ(c.constraints.size(), 1u);  // ∇/∇_ref >= 0.998 by default (Table III)
  EXPECT_EQ(c.constraints[0].quantity, "displacement_ratio");
  EXPECT_DOUBLE_EQ(*c.constraints[0].min, 0.998);
  EXPECT_DOUBLE_EQ(c.design.dcp_max, 0.01);
  EXPECT_DOUBLE_EQ(c.design.dlp_max, 0.02);
  EXPECT_EQ(c.free_variables().size(), 3u);
  EXPECT_EQ(c.optimizer.algorithm, "moga");
  EXPECT_DOUBLE_EQ(c.optimizer.crossover_rate, 1.0);
  EXPECT_DOUBLE_EQ(c.optimizer.mutation_rate, 0.02);
  EXPECT_DOUBLE_EQ(c.condition.reynolds, 3.11e6);
  EXPECT_EQ(c.output, fs::path("/studies/out-s"));
}

TEST(StudyConfig, RelativePathsAreTakenFromTheStudyFilesFolder) {
  const auto c = st::parse_study(
      "[study]\noutput = \"res\"\n[[parents]]\nfile = \"../hulls/a.igs\"\n[design]\nT = 0\n",
      kFile);
  EXPECT_EQ(c.output, fs::path("/studies/res"));
  EXPECT_EQ(c.parents[0].file, fs::path("/hulls/a.igs"));
  EXPECT_EQ(c.parents[0].name, "a");
}

TEST(StudyConfig, UnknownKeyNamesTheKeyTheFileAndTheLine) {
  const std::string e = error_of(two_parents() + "\n[grid]\nlevel = \"coarse\"\nlevle = 3\n");
  EXPECT_NE(e.find("/studies/s.toml:11"), std::string::npos) << e;
  EXPECT_NE(e.find("'grid.levle'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  const std::string top = error_of(two_parents() + "[gird]\nlevel = \"coarse\"\n");
  EXPECT_NE(top.find("'gird'"), std::string::npos) << top;
  EXPECT_NE(top.find(":8"), std::string::npos) << top;
  const std::string in_parent =
      error_of("[[parents]]\nfile = \"a.igs\"\nunits = \"mm\"\n[design]\nT = 0\n");
  EXPECT_NE(in_parent.find("'parents[0].units'"), std::string::npos) << in_parent;
  EXPECT_NE(in_parent.find(":3"), std::string::npos) << in_parent;
}

TEST(StudyConfig, WrongTypesAreErrors) {
  EXPECT_NE(error_of(two_parents() + "[condition]\nreynolds = \"high\"\n")
                .find("'condition.reynolds': must be a number"),
            std::string::npos);
  EXPECT_NE(error_of(two_parents() + "[optimizer]\npop = 10.5\n")
                .find("'optimizer.pop': must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of(two_parents() + "[objectives]\nminimize = \"DHP\"\n").find("array of strings"),
            std::string::npos);
  EXPECT_NE(error_of("grid = 3\n" + two_parents()).find("must be a table"), std::string::npos);
  const std::string e = error_of(two_parents() + "[design]\nT = [0, \"one\"]\n");
  EXPECT_NE(e.find("'design.T'"), std::string::npos) << e;
  EXPECT_NE(e.find(":9"), std::string::npos) << e;
}

TEST(StudyConfig, ImpossibleValuesAreErrors) {
  auto has = [](const std::string& e, const std::string& what) {
    return e.find(what) != std::string::npos ? ::testing::AssertionSuccess()
                                             : ::testing::AssertionFailure() << e;
  };
  EXPECT_TRUE(has(error_of(two_parents() + "[condition]\nreynolds = -1.0\n"),
                  "'condition.reynolds': -1 is not allowed"));
  EXPECT_TRUE(has(error_of(two_parents() + "[design]\ndCp = [-2.0, 1.0]\n"),
                  "'design.dCp': the range must lie within [-1, 1]"));
  EXPECT_TRUE(
      has(error_of(two_parents() + "[design]\nT = [0.8, 0.2]\n"), "lower bound above upper bound"));
  EXPECT_TRUE(has(error_of(two_parents() + "[design]\nT = 0\ndCp = 0\ndLp = 0\n"),
                  "no free design variable"));
  EXPECT_TRUE(has(error_of(two_parents() + "[objectives]\nminimize = [\"DHP\", \"speed\"]\n"),
                  "unknown quantity 'speed'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[objectives]\nminimize = [\"DHP\"]\n"),
                  "needs two or more objectives"));
  EXPECT_TRUE(has(error_of(two_parents() + "[optimizer]\nalgorithm = \"pso\"\n"),
                  "'optimizer.algorithm': 'pso' is not one of"));
  EXPECT_TRUE(
      has(error_of(two_parents() + "[manoeuvring]\ntest = \"10-10\"\n"), "'manoeuvring.test'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[[constraints]]\nquantity = \"cb\"\n"),
                  "give min, max or both"));
  EXPECT_TRUE(has(
      error_of(two_parents() +
               "[[correlation]]\nquantity = \"DHP\"\ncomputed = [1.0, 2.0]\nmeasured = [1.0]\n"),
      "one measured value per computed value"));
  EXPECT_TRUE(has(error_of(two_parents() + "[rans]\npressure_relaxation = 1.5\n"),
                  "'rans.pressure_relaxation'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[rans]\nfreeze_eddy_viscosity = -1\n"),
                  "'rans.freeze_eddy_viscosity'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[selfprop]\nload_relaxation = 0.0\n"),
                  "'selfprop.load_relaxation'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[selfprop]\nload_relaxation = 1.5\n"),
                  "'selfprop.load_relaxation'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[selfprop]\npropeller_induction = \"vortex\"\n"),
                  "'selfprop.propeller_induction': applies to propeller_model"));
  EXPECT_TRUE(has(error_of(two_parents() + "[selfprop]\npropeller_induction = \"lattice\"\n"),
                  "'selfprop.propeller_induction'"));
  EXPECT_TRUE(has(error_of(two_parents() + "[optimizer]\nxtol_abs = -0.01\n"),
                  "'optimizer.xtol_abs': -0.01 is not allowed"));
  EXPECT_TRUE(has(error_of("[design]\nT = [0, 1]\n"), "[[parents]]"));
  EXPECT_TRUE(has(error_of("[[parents]]\nfile = \"a.igs\"\n[design]\nT = [0, 1]\n"),
                  "blending needs two parents"));
  EXPECT_TRUE(has(error_of(two_parents() + "[study\n"), "/studies/s.toml:8"));  // TOML syntax error
}

TEST(StudyConfig, ResultDefiningJsonIgnoresWorkers) {
  const auto a = st::parse_study(two_parents() + "[optimizer]\nworkers = 1\n", kFile);
  const auto b = st::parse_study(two_parents() + "[optimizer]\nworkers = 4\n", kFile);
  const auto c = st::parse_study(two_parents() + "[optimizer]\nseed = 2\n", kFile);
  EXPECT_EQ(st::result_defining_json(a), st::result_defining_json(b));
  EXPECT_NE(st::result_defining_json(a), st::result_defining_json(c));
  // The load relaxation enters the identity only when not the default, so studies started before
  // the key existed keep theirs and resume.
  const auto d = st::parse_study(two_parents() + "[selfprop]\nload_relaxation = 1.0\n", kFile);
  const auto e = st::parse_study(two_parents() + "[selfprop]\nload_relaxation = 0.5\n", kFile);
  EXPECT_EQ(e.selfprop.load_relaxation, 0.5);
  EXPECT_EQ(st::result_defining_json(a), st::result_defining_json(d));
  EXPECT_NE(st::result_defining_json(a), st::result_defining_json(e));
  // The same for the SQP's absolute step tolerance.
  const auto f = st::parse_study(two_parents() + "[optimizer]\nxtol_abs = 0.0\n", kFile);
  const auto g = st::parse_study(two_parents() + "[optimizer]\nxtol_abs = 0.01\n", kFile);
  EXPECT_EQ(g.optimizer.xtol_abs, 0.01);
  EXPECT_EQ(st::result_defining_json(a), st::result_defining_json(f));
  EXPECT_NE(st::result_defining_json(a), st::result_defining_json(g));
  // The vortex induction is a different study; momentum (the default) keeps the old identity.
  const auto v =
      st::parse_study(two_parents() +
                          "[selfprop]\npropeller_model = \"interactive\"\npropeller_induction = "
                          "\"vortex\"\n",
                      kFile);
  const auto m =
      st::parse_study(two_parents() +
                          "[selfprop]\npropeller_model = \"interactive\"\npropeller_induction = "
                          "\"momentum\"\n",
                      kFile);
  const auto im =
      st::parse_study(two_parents() + "[selfprop]\npropeller_model = \"interactive\"\n", kFile);
  EXPECT_EQ(v.selfprop.propeller_induction, "vortex");
  EXPECT_EQ(st::result_defining_json(m), st::result_defining_json(im));
  EXPECT_NE(st::result_defining_json(v), st::result_defining_json(im));
  // Pressure relaxation: unset is the solver's automatic rule, which differs from a fixed 1 (no
  // drop on a stall), so the two are different studies; a value given is passed on as given.
  const auto h = st::parse_study(two_parents() + "[rans]\npressure_relaxation = 1.0\n", kFile);
  const auto i = st::parse_study(two_parents() + "[rans]\npressure_relaxation = 0.5\n", kFile);
  EXPECT_FALSE(a.rans.pressure_relaxation.has_value());
  ASSERT_TRUE(i.rans.pressure_relaxation.has_value());
  EXPECT_EQ(*i.rans.pressure_relaxation, 0.5);
  EXPECT_NE(st::result_defining_json(a), st::result_defining_json(h));
  EXPECT_NE(st::result_defining_json(h), st::result_defining_json(i));
}

// Least squares worked by hand: points (0, 0), (1, 1), (2, 1): c̄ = 1, m̄ = 2/3, Σ(c − c̄)² = 2,
// Σ(c − c̄)(m − m̄) = 1, so a = 1/2 and b = 2/3 − 1/2 = 1/6.
TEST(Correlation, LinearLeastSquares) {
  const auto l = st::fit_correlation({"DHP", {0.0, 1.0, 2.0}, {0.0, 1.0, 1.0}, "linear"});
  EXPECT_NEAR(l.a, 0.5, 1e-15);
  EXPECT_NEAR(l.b, 1.0 / 6.0, 1e-15);
  // Exact data on a line is reproduced: measured = 0.9 computed + 12.
  const auto e =
      st::fit_correlation({"DHP", {100.0, 120.0, 150.0}, {102.0, 120.0, 147.0}, "linear"});
  EXPECT_NEAR(e.a, 0.9, 1e-12);
  EXPECT_NEAR(e.b, 12.0, 1e-9);
}

TEST(Correlation, ProportionalAndOnePair) {
  // Through the origin: a = Σcm / Σc² = (1·2 + 2·3) / (1 + 4) = 8/5.
  const auto p = st::fit_correlation({"OSA", {1.0, 2.0}, {2.0, 3.0}, "proportional"});
  EXPECT_NEAR(p.a, 1.6, 1e-15);
  EXPECT_EQ(p.b, 0.0);
  const auto one = st::fit_correlation({"OSA", {8.0}, {6.0}, "linear"});
  EXPECT_NEAR(one.a, 0.75, 1e-15);
  EXPECT_EQ(one.b, 0.0);
}

TEST(Correlation, AppliedToItsQuantityOnlyIdentityElsewhere) {
  const st::Correlations c({{"DHP", {0.0, 1.0, 2.0}, {0.0, 1.0, 1.0}, "linear"}});
  const auto out = c.apply({{"DHP", 4.0}, {"OSA", 7.5}});
  EXPECT_NEAR(out.at("DHP"), 0.5 * 4.0 + 1.0 / 6.0, 1e-14);
  EXPECT_EQ(out.at("OSA"), 7.5);
  EXPECT_EQ(st::Correlations{}.apply({{"DHP", 4.0}}).at("DHP"), 4.0);
}

TEST(StudyPipeline, DesignVectorHoldsTheFreeVariablesOnly) {
  auto c =
      st::parse_study(two_parents() + "[design]\nT = [0, 1]\ndCp = 0.25\ndLp = [-1, 1]\n", kFile);
  const std::vector<double> x{0.3, -0.5};
  const auto d = st::design_from_vector(c, x);
  EXPECT_EQ(d.t, 0.3);
  EXPECT_EQ(d.dcp, 0.25);
  EXPECT_EQ(d.dlp, -0.5);
  EXPECT_EQ(st::vector_from_design(c, d), x);
}

TEST(StudyPipeline, ConstraintValuesAreScaledByTheirBound) {
  const st::ConstraintSpec k{"displacement_ratio", 0.998, std::nullopt};
  EXPECT_NEAR(st::constraint_value(k, 0.998), 0.0, 1e-16);
  EXPECT_GT(st::constraint_value(k, 0.99), 0.0);
  // On the bound up to rounding (where SLSQP ends on an active constraint): feasible, not by 6e-15
  // infeasible; a real violation of 1e-9 stays one.
  EXPECT_EQ(st::constraint_value(k, 0.9979999999999943), 0.0);
  EXPECT_GT(st::constraint_value(k, 0.998 - 1e-9), 0.0);
  EXPECT_NEAR(st::constraint_value(k, 1.0), -0.002 / 0.998, 1e-15);
  const st::ConstraintSpec both{"OSA", 2.0, 10.0};
  EXPECT_NEAR(st::constraint_value(both, 12.0), 0.2, 1e-15);
  EXPECT_NEAR(st::constraint_value(both, 1.0), 0.5, 1e-15);
}

TEST(StudyPipeline, ParentsAreReproducedAndTheStagesRecordTheirFailures) {
  const auto c = st::parse_study(
      two_parents() + "[objectives]\nminimize = [\"OSA\", \"wetted_surface\"]\n", kFile);
  const st::Parents p = st::load_parents(c);
  ASSERT_EQ(p.hulls.size(), 2u);
  // T = 0 and T = 1 give the parents (Eq. 11), so their hydrostatics are the parents' own.
  for (int k = 0; k < 2; ++k) {
    const auto hull = st::modify_stage(p, c.design, {static_cast<double>(k), 0.0, 0.0});
    const auto h = hullopt::nurbs::hydrostatics(hull);
    EXPECT_DOUBLE_EQ(h.volume, p.hydrostatics[static_cast<std::size_t>(k)].volume);
    const auto q = st::hydrostatic_quantities(h, p.reference_hydrostatics());
    EXPECT_DOUBLE_EQ(q.at("displacement_ratio"), h.volume / p.hydrostatics[0].volume);
  }
  // The blend's control points are linear in T; the volume is not (it is cubic in the poles),
  // but between parents this close (equal sectional areas) the mid blend stays within 1e-3.
  const auto mid = hullopt::nurbs::hydrostatics(st::modify_stage(p, c.design, {0.5, 0.0, 0.0}));
  const double mean_volume = 0.5 * (p.hydrostatics[0].volume + p.hydrostatics[1].volume);
  EXPECT_NEAR(mid.volume / mean_volume, 1.0, 1e-3);

  const fs::path dir = fs::temp_directory_path() / "hullopt_test_study_pipeline";
  const st::Pipeline pipe(c, p);
  const auto ok = pipe.evaluate({0.0, 0.0, 0.0}, dir / "a");
  ASSERT_EQ(ok.status, "ok") << ok.reason;
  ASSERT_EQ(ok.objectives.size(), 2u);
  EXPECT_GT(ok.objectives[0], 0.0);  // an overshoot angle, degrees
  EXPECT_DOUBLE_EQ(ok.objectives[1], p.hydrostatics[0].wetted_surface);
  for (const char* f :
       {"hull.igs", "hydrostatics.json", "zigzag.json", "zigzag.csv", "log.txt", "result.json"})
    EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
  // A bound no design meets (∇/∇_ref >= 1.01) stops U at the gate, with its constraint value,
  // before any later stage writes a file.
  const auto strict =
      st::parse_study(two_parents() + "[objectives]\nminimize = [\"OSA\", \"wetted_surface\"]\n" +
                          "[[constraints]]\nquantity = \"displacement_ratio\"\nmin = 1.01\n",
                      kFile);
  const st::Pipeline gated(strict, p);
  const auto u = gated.evaluate({1.0, 0.0, 0.0}, dir / "b");
  EXPECT_EQ(u.status, "infeasible");
  EXPECT_NE(u.reason.find("displacement_ratio"), std::string::npos) << u.reason;
  ASSERT_EQ(u.constraints.size(), 1u);
  EXPECT_NEAR(u.constraints[0], (1.01 - p.hydrostatics[1].volume / p.hydrostatics[0].volume) / 1.01,
              1e-9);
  EXPECT_FALSE(fs::exists(dir / "b" / "zigzag.json"));
  fs::remove_all(dir);
}

TEST(StudyPipeline, MissingStagesAreNamedSeamsNotNumbers) {
  auto c = st::parse_study(two_parents(), kFile);
  const st::Parents p = st::load_parents(c);
  const auto hull = st::modify_stage(p, c.design, {0.5, 0.0, 0.0});
  if (st::stage_unavailable("towed")) {
    try {
      (void)st::towed_stage(c, hull, hullopt::nurbs::hydrostatics(hull), fs::temp_directory_path());
      FAIL() << "the towed stage returned without a solver";
    } catch (const st::StageFailure& e) {
      EXPECT_NE(std::string(e.what()).find("not available in this build"), std::string::npos)
          << e.what();
    }
  }
}

// The example on the shared KVLCC2 file (examples/kvlcc2): its study file loads, its parent
// resolves and imports with the file's options, and the modification it runs does what Eq. 12
// promises on that hull: the after body's Cp moves by ΔCp = dCp·ΔCp_max, Lpp stays.
TEST(StudyExamples, Kvlcc2CpCurveStudyModifiesTheSharedHullAsAsked) {
  const fs::path f = fs::path(HULLOPT_SOURCE_DIR) / "examples/kvlcc2/cp-curve.toml";
  const auto c = st::load_study(f);
  ASSERT_EQ(c.parents.size(), 1u);
  if (!fs::exists(c.parents[0].file))
    GTEST_SKIP() << c.parents[0].file << " is absent (../shared/reference not beside the project)";
  const st::Parents p = st::load_parents(c);
  const auto& h0 = p.hydrostatics[0];
  for (double dcp : {-1.0, 1.0}) {
    const auto h = hullopt::nurbs::hydrostatics(st::modify_stage(p, c.design, {0.0, dcp, 0.0}));
    EXPECT_NEAR(h.cp_aft - h0.cp_aft, dcp * c.design.dcp_max, 0.05 * c.design.dcp_max) << dcp;
    EXPECT_NEAR(h.cp_fwd, h0.cp_fwd, 1e-4);
    EXPECT_NEAR(h.lpp, h0.lpp, 1e-9 * h0.lpp);
  }
}
