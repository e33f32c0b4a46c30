// hullopt selfprop GRID|HULL.igs --rn RN …: the self-propulsion simulator (docs/selfprop.md).
// A hull file is gridded with gridgen (the hull options are those of `hullopt hull`); a grid file
// is a .vts with boundary tags (rans::read_grid_vts, as `hullopt rans` reads) or a Plot3D .xyz,
// which has no tags and is taken with the hull O–O tags of gridgen (i ends polar, j ends symmetry,
// k = 0 wall, k = max far field). Writes OUTDIR/selfprop.json, the disk-plane fields disk.csv /
// disk.vtk and the flow field flow.vts.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/grid/writers.hpp"
#include "hullopt/selfprop/propeller.hpp"
#include "hullopt/selfprop/result_io.hpp"
#include "hullopt/selfprop/self_propulsion.hpp"
#if defined(HULLOPT_SELFPROP_HAVE_RANS)
#include "hullopt/rans/solver.hpp"
#include "hullopt/rans/vts.hpp"
#include "hullopt/selfprop/rans_flow.hpp"
#endif

namespace hullopt::app {

namespace sp = hullopt::selfprop;
namespace fs = std::filesystem;

namespace {

struct Options {
  std::string input, propeller, out, model = "baldwin-lomax", level = "medium";
  std::string propeller_model = "prescribed";
  std::string propeller_induction = "momentum";
  std::optional<double> rn, form_factor;
  double scale = 1.0, delta_cf = 0.0, load_relaxation = 1.0;
  std::string delta_cf_text;
  int towed_iterations = 3000, iterations_per_update = 100, max_updates = 60, threads = 0;
  bool json = false;
  HullOptions hull;
};

bool is_iges(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".igs" || e == ".iges";
}

// Lowest wall point: the keel, for the default propeller's height.
double keel_depth(const grid::StructuredGrid& g) {
  double zmin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < g.nj; ++j)
    for (int i = 0; i < g.ni; ++i) zmin = std::min(zmin, g.point(i, j, 0).z());
  return -zmin;
}

void run(const Options& o) {
  if (!o.rn || !(*o.rn > 0.0))
    throw UserError("selfprop: --rn (model Reynolds number U Lpp/nu) must be positive");
  if (!(o.scale >= 1.0))
    throw UserError("selfprop: --scale must be at least 1 (ship Lpp / model Lpp)");
  if (!(o.load_relaxation > 0.0 && o.load_relaxation <= 1.0))
    throw UserError("selfprop: --load-relaxation must be in (0, 1] (1: each new load in full)");
  const fs::path input(o.input);
  if (!fs::exists(input))
    throw UserError("selfprop: " + o.input + " does not exist (give a hull .igs or a grid .xyz)");
#if !defined(HULLOPT_SELFPROP_HAVE_RANS)
  throw UserError("selfprop: this build has no RANS solver (rans module missing)");
#else
  // Grid and draft.
  grid::StructuredGrid grid;
  double draft = 0.0;
  std::optional<sp::Propeller> prop;
  if (!o.propeller.empty()) {
    try {
      prop = sp::read_propeller_file(o.propeller);
    } catch (const sp::PropellerError& e) {
      throw UserError(e.what());
    }
  }
  if (is_iges(input)) {
    const LoadedHull lh = load_hull(input, o.hull);
    draft = lh.hull.draft;
    const sp::Propeller p = prop ? *prop : sp::default_tanker_propeller(lh.hull.lpp, draft);
    grid::GridSettings gs;
    gs.cells = grid::cell_counts(o.level == "coarse" ? grid::GridLevel::Coarse
                                 : o.level == "fine" ? grid::GridLevel::Fine
                                                     : grid::GridLevel::Medium);
    gs.reynolds = *o.rn;
    gs.propeller =
        grid::PropellerDisk{p.geometry.centre.x(), p.geometry.centre.z(), p.geometry.diameter,
                            p.geometry.diameter * p.geometry.hub_ratio};
    std::cerr << "selfprop: gridding " << input.filename().string() << " (" << o.level << ")\n";
    try {
      grid = grid::generate_hull_grid(lh.hull, gs).grid;
    } catch (const std::exception& e) {
      throw UserError(std::string("selfprop: the hull could not be gridded: ") + e.what());
    }
  } else if (input.extension() == ".vts") {
    try {
      grid = rans::read_grid_vts(input);
    } catch (const std::exception& e) {
      throw UserError("selfprop: " + o.input + ": " + e.what());
    }
    if (o.hull.lpp) grid.lpp = *o.hull.lpp;
    draft = keel_depth(grid);
  } else {
    try {
      grid = grid::read_plot3d(input);
    } catch (const std::exception& e) {
      throw UserError("selfprop: " + o.input + ": not a Plot3D grid (" + e.what() + ")");
    }
    grid.fill_tags(grid::Side::IMin, grid::Boundary::Polar);
    grid.fill_tags(grid::Side::IMax, grid::Boundary::Polar);
    grid.fill_tags(grid::Side::JMin, grid::Boundary::Symmetry);
    grid.fill_tags(grid::Side::JMax, grid::Boundary::Symmetry);
    grid.fill_tags(grid::Side::KMin, grid::Boundary::Wall);
    grid.fill_tags(grid::Side::KMax, grid::Boundary::FarField);
    if (o.hull.lpp) grid.lpp = *o.hull.lpp;
    draft = keel_depth(grid);
  }
  if (!prop) prop = sp::default_tanker_propeller(grid.lpp, draft);

  rans::Settings rs;
  rs.reynolds = *o.rn;
  rs.model = o.model == "laminar"       ? rans::TurbulenceModel::Laminar
             : o.model == "k-omega-sst" ? rans::TurbulenceModel::KOmegaSST
                                        : rans::TurbulenceModel::BaldwinLomax;
  rs.max_iterations = o.towed_iterations;
  rs.threads = o.threads;
  sp::Conditions c;
  c.reynolds = *o.rn;
  c.scale_ratio = o.scale;
  c.delta_cf = o.delta_cf;
  if (o.delta_cf_text == "ittc78") c.delta_cf = sp::ittc78_roughness_allowance(grid.lpp * o.scale);
  c.form_factor = o.form_factor;
  sp::Settings ss;
  ss.towed_iterations = o.towed_iterations;
  ss.iterations_per_update = o.iterations_per_update;
  ss.max_updates = o.max_updates;
  ss.load_relaxation = o.load_relaxation;
  ss.induction =
      o.propeller_induction == "vortex" ? sp::Induction::Vortex : sp::Induction::Momentum;
  ss.propeller_model = o.propeller_model == "interactive" ? sp::PropellerModel::Interactive
                                                          : sp::PropellerModel::Prescribed;

  fs::create_directories(o.out);
  sp::SelfPropulsionResult r;
  try {
    rans::Solver solver(grid, rs);
    sp::RansFlow flow(solver, grid);
    r = sp::run_self_propulsion(
        flow, *prop, c, ss, [](const std::string& m) { std::cerr << "selfprop: " << m << '\n'; });
    solver.write_vtk(fs::path(o.out) / "flow.vts");
  } catch (const sp::PropellerError& e) {
    throw UserError(std::string("selfprop: ") + e.what());
  } catch (const rans::SetupError& e) {
    throw UserError(std::string("selfprop: the solver cannot use this grid: ") + e.what());
  }
  nlohmann::json j = sp::to_json(r);
  j["input"] = o.input;
  j["scale"] = o.scale;
  {
    const fs::path tmp = fs::path(o.out) / "selfprop.json.tmp";
    std::ofstream(tmp) << j.dump(2) << '\n';
    fs::rename(tmp, fs::path(o.out) / "selfprop.json");
  }
  sp::write_disk_csv(fs::path(o.out) / "disk.csv", r);
  sp::write_disk_vtk(fs::path(o.out) / "disk.vtk", r);
  if (o.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "n " << r.n << " 1/s, J " << r.j << ", K_T " << r.kt << ", 10K_Q " << 10 * r.kq
              << ", 1-t " << r.factors.one_minus_t << ", 1-w_T " << r.factors.one_minus_wt
              << ", eta_D " << r.factors.eta_d << ", DHP " << r.factors.dhp_w << " W ("
              << r.factors.dhp_ps << " PS)" << (r.converged ? "" : "  [NOT converged]") << '\n';
  }
#endif
}

}  // namespace

void add_selfprop_commands(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "selfprop", "Self-propulsion point: RANS + body-force propeller, 1-t, 1-w_T, eta, DHP");
  cmd->add_option("INPUT", o->input,
                  "Hull (.igs, gridded with gridgen) or grid (.vts with tags, or Plot3D .xyz)")
      ->required();
  cmd->add_option("--rn", o->rn, "Model Reynolds number U Lpp / nu")->required();
  cmd->add_option("--propeller", o->propeller,
                  "Propeller file (TOML, docs/selfprop.md); default: B4-43 in KP458 proportions");
  cmd->add_option("--scale", o->scale, "Scale ratio lambda = ship Lpp / model Lpp (1: no SFC)");
  cmd->add_option("--delta-cf", o->delta_cf_text, "Roughness allowance: a number, or ittc78")
      ->each([o](const std::string& v) {
        if (v == "ittc78") return;
        try {
          std::size_t used = 0;
          o->delta_cf = std::stod(v, &used);
          if (used != v.size()) throw std::invalid_argument(v);
        } catch (const std::exception&) {
          throw UserError("selfprop: --delta-cf must be a number or ittc78, not '" + v + "'");
        }
      });
  cmd->add_option("--form-factor", o->form_factor, "1 + k (default: C_T(Tow) / C_F0 of the model)");
  cmd->add_option("--model", o->model, "Turbulence model")
      ->check(CLI::IsMember({"laminar", "baldwin-lomax", "k-omega-sst"}));
  cmd->add_option("--level", o->level, "Grid level for a hull input")
      ->check(CLI::IsMember({"coarse", "medium", "fine"}));
  cmd->add_option("--towed-iterations", o->towed_iterations,
                  "Most RANS iterations of the towed run");
  cmd->add_option("--iterations-per-update", o->iterations_per_update,
                  "RANS iterations between propeller updates");
  cmd->add_option("--max-updates", o->max_updates, "Most propeller updates");
  cmd->add_option("--load-relaxation", o->load_relaxation,
                  "Fraction of each new propeller load put in the flow (0 < w <= 1; 1: all)");
  cmd->add_option("--propeller-model", o->propeller_model,
                  "Body force: prescribed (Hough-Ordway from the open-water curves) or "
                  "interactive (blade elements in the local inflow)")
      ->check(CLI::IsMember({"prescribed", "interactive"}));
  cmd->add_option("--propeller-induction", o->propeller_induction,
                  "Interactive model: induced velocities from strip momentum per panel "
                  "(momentum) or from the bound and free vortices of all panels (vortex)")
      ->check(CLI::IsMember({"momentum", "vortex"}));
  cmd->add_option("--threads", o->threads, "Solver threads (0: all)");
  cmd->add_option("-o,--output", o->out, "Output folder")->required();
  cmd->add_flag("--json", o->json, "Print selfprop.json to stdout");
  add_hull_options(*cmd, o->hull);
  cmd->callback([o] { run(*o); });
}

}  // namespace hullopt::app
