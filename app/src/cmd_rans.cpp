// hullopt rans GRID.vts …: the double-body towing solution on a structured grid.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "hullopt/app/commands.hpp"
#include "hullopt/rans/solver.hpp"
#include "hullopt/rans/vts.hpp"

namespace hullopt::app {
namespace {

namespace fs = std::filesystem;

struct RansOptions {
  std::string grid;
  double rn = 1e6;
  std::string model = "bl";
  int iterations = 2000;
  int threads = 0;
  std::string out;
  double rho = 0.0, u0 = 0.0;
  double wake_x = std::numeric_limits<double>::quiet_NaN();
  double wake_y = 0.0, wake_z = std::numeric_limits<double>::quiet_NaN();
  double wake_radius = 0.0, wake_hub = 0.2;
  double pressure_relaxation = std::numeric_limits<double>::quiet_NaN();  // NaN: automatic
  double velocity_relaxation = rans::Settings{}.velocity_relaxation;
  int freeze_eddy_viscosity = 0;
  double sst_tu = 0.01, sst_viscosity_ratio = 10.0;
  bool implicit_symmetry = false, lagged_symmetry = false;  // neither: the model's default
};

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream os(file);
  os << text;
  if (!os) throw UserError("cannot write " + file.string());
}

void run_rans(const RansOptions& o) {
  rans::Settings s;
  if (o.model == "bl")
    s.model = rans::TurbulenceModel::BaldwinLomax;
  else if (o.model == "sst")
    s.model = rans::TurbulenceModel::KOmegaSST;
  else if (o.model == "laminar")
    s.model = rans::TurbulenceModel::Laminar;
  else
    throw UserError("--model " + o.model + ": use bl, sst or laminar");
  if (!(o.rn >= 1.0 && o.rn <= 1e10))
    throw UserError("--rn " + std::to_string(o.rn) + ": give a Reynolds number in 1 … 1e10");
  if (o.iterations < 1 || o.iterations > 10000000)
    throw UserError("--iterations must be in 1 … 1e7");
  if (o.threads < 0) throw UserError("--threads must be >= 0 (0 = all cores)");
  if ((o.rho > 0.0) != (o.u0 > 0.0))
    throw UserError("--rho and --u0 go together (newtons at model scale)");
  const bool auto_relaxation = std::isnan(o.pressure_relaxation);
  if (!auto_relaxation && !(o.pressure_relaxation > 0.0 && o.pressure_relaxation <= 1.0))
    throw UserError(
        "--pressure-relaxation must be in (0, 1]; leave it out for the automatic choice");
  if (!(o.velocity_relaxation > 0.0 && o.velocity_relaxation < 1.0))
    throw UserError(
        "--velocity-relaxation must be in (0, 1) (default 0.8; lower it where a run "
        "diverges)");
  s.velocity_relaxation = o.velocity_relaxation;
  if (o.freeze_eddy_viscosity < 0)
    throw UserError("--freeze-eddy-viscosity must be >= 0 (0 = never freeze)");
  if (!(o.sst_tu > 0.0 && o.sst_tu <= 0.2))
    throw UserError("--sst-tu must be in (0, 0.2] (free-stream turbulence intensity; 0.01 = 1 %)");
  if (!(o.sst_viscosity_ratio > 0.0 && o.sst_viscosity_ratio <= 1e4))
    throw UserError("--sst-viscosity-ratio must be in (0, 1e4] (free-stream nu_t/nu)");
  s.sst_freestream_intensity = o.sst_tu;
  s.sst_freestream_viscosity_ratio = o.sst_viscosity_ratio;
  if (!auto_relaxation) s.pressure_relaxation = o.pressure_relaxation;
  s.eddy_viscosity_freeze = o.freeze_eddy_viscosity;
  if (o.implicit_symmetry && o.lagged_symmetry)
    throw UserError("--implicit-symmetry and --lagged-symmetry exclude each other");
  if (o.implicit_symmetry || o.lagged_symmetry) s.implicit_symmetry = o.implicit_symmetry;
  s.reynolds = o.rn;
  s.max_iterations = o.iterations;
  s.threads = o.threads;

  grid::StructuredGrid g;
  try {
    g = rans::read_grid_vts(o.grid);
  } catch (const std::exception& e) {
    throw UserError(std::string("grid ") + o.grid + ": " + e.what());
  }
  std::unique_ptr<rans::Solver> solver;
  try {
    solver = std::make_unique<rans::Solver>(g, s);
  } catch (const std::exception& e) {
    throw UserError(std::string("grid ") + o.grid + ": " + e.what());
  }
  std::printf("%s: %zu cells, Rn %.4g, model %s\n", o.grid.c_str(), solver->cell_count(), o.rn,
              o.model.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  const rans::RunReport rep =
      solver->run(o.iterations);  // DivergenceError: exit 1, nothing written
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rep.divergence_restarts > 0)
    std::printf(
        "diverged and started again %d time(s), each at half the pressure relaxation, now %g "
        "(automatic relaxation, docs/rans.md); iterations counted from the last start\n",
        rep.divergence_restarts, solver->pressure_relaxation());
  if (const int drop = solver->pressure_relaxation_drop(); drop > 0)
    std::printf(
        "pressure relaxation 1 -> %g after iteration %d: the continuity residual was %.3g "
        "and not falling (docs/rans.md)\n",
        solver->pressure_relaxation(), drop,
        static_cast<std::size_t>(drop) <= rep.history.size()
            ? rep.history[static_cast<std::size_t>(drop) - 1].mass
            : 0.0);
  const rans::Forces f = solver->forces();
  const auto ws = solver->wall_statistics();

  // Nominal wake: by default a disk at the propeller plane x = 0.9825 Lpp, radius 0.25 T, centre
  // 0.65 T below the waterline, T the depth of the wall (override with --wake-*).
  double depth = 0.0;
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) depth = std::max(depth, -g.point(i, j, k).z());
  double tdraft = 0.0;
  {
    // Wall faces only (KMin side commonly, but read every side's tags).
    for (int side = 0; side < 6; ++side) {
      const auto sd = static_cast<grid::Side>(side);
      const auto ex = g.side_extent(sd);
      for (int b = 0; b < ex[1]; ++b)
        for (int a = 0; a < ex[0]; ++a) {
          if (g.tag(sd, a, b) != grid::Boundary::Wall) continue;
          int i = 0, j = 0, k = 0;
          if (side < 2) {
            i = side == 0 ? 0 : g.ni - 1;
            j = a;
            k = b;
          } else if (side < 4) {
            j = side == 2 ? 0 : g.nj - 1;
            i = a;
            k = b;
          } else {
            k = side == 4 ? 0 : g.nk - 1;
            i = a;
            j = b;
          }
          tdraft = std::max(tdraft, -g.point(i, j, k).z());
        }
    }
  }
  rans::WakeSpec wk;
  wk.x = std::isnan(o.wake_x) ? 0.9825 * g.lpp : o.wake_x;
  wk.y = o.wake_y;
  wk.radius = o.wake_radius > 0.0 ? o.wake_radius : 0.25 * tdraft;
  wk.z = std::isnan(o.wake_z) ? -0.65 * tdraft : o.wake_z;
  wk.hub_radius = o.wake_hub * wk.radius;
  rans::WakeField wake;
  const bool have_wake = wk.radius > 0.0;
  if (have_wake) wake = solver->nominal_wake(wk);

  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw UserError("-o " + o.out + ": cannot create the folder: " + ec.message());
  const fs::path dir(o.out);
  const double cf0 = 0.075 / std::pow(std::log10(o.rn) - 2.0, 2);
  nlohmann::json j;
  j["grid"] = o.grid;
  j["cells"] = solver->cell_count();
  j["reynolds"] = o.rn;
  j["model"] = o.model;
  j["ct"] = f.ct;
  j["cf"] = f.cf;
  j["cp"] = f.cp;
  j["force_coefficients"] = {f.total.x(), f.total.y(), f.total.z()};
  j["s0_m2"] = f.s0;
  j["cf0_ittc57"] = cf0;
  j["form_factor"] = f.ct / cf0;
  j["iterations"] = rep.total_iterations;
  j["converged"] = rep.converged;
  j["residuals_final"] = rep.history.empty()
                             ? nlohmann::json()
                             : nlohmann::json{{"mass", rep.history.back().mass},
                                              {"momentum", rep.history.back().momentum}};
  j["yplus_mean"] = ws.yplus_mean;
  j["yplus_max"] = ws.yplus_max;
  j["wall_time_s"] = wall;
  j["threads"] = o.threads;
  j["implicit_symmetry"] = solver->settings().implicit_symmetry.value_or(false);
  j["velocity_relaxation"] = solver->settings().velocity_relaxation;
  // "auto" (1, dropping once when continuity stalls) or the value given; the value in use at the
  // end and the iteration it dropped after (0: never).
  j["pressure_relaxation"] = {{"mode", auto_relaxation ? "auto" : "set"},
                              {"final", solver->pressure_relaxation()},
                              {"dropped_at_iteration", solver->pressure_relaxation_drop()},
                              {"divergence_restarts", solver->divergence_restarts()}};
  if (have_wake) {
    j["wake"] = {{"x_m", wk.x},
                 {"y_m", wk.y},
                 {"z_m", wk.z},
                 {"radius_m", wk.radius},
                 {"hub_radius_m", wk.hub_radius},
                 {"one_minus_wn", wake.mean_axial}};
  }
  if (o.rho > 0.0) {
    const auto n = rans::to_newtons(f, o.rho, o.u0);
    j["newtons"] = {{"rho", o.rho},
                    {"u0", o.u0},
                    {"total", {n.total.x(), n.total.y(), n.total.z()}},
                    {"friction", {n.friction.x(), n.friction.y(), n.friction.z()}},
                    {"pressure", {n.pressure.x(), n.pressure.y(), n.pressure.z()}}};
  }
  std::string csv =
      "iteration,mass,momentum_x,momentum_y,momentum_z,ct,cf,cp,pressure_iterations,k,omega,"
      "pressure_relaxation\n";
  for (const auto& r : rep.history) {
    char line[256];
    std::snprintf(line, sizeof line, "%d,%.6e,%.6e,%.6e,%.6e,%.8e,%.8e,%.8e,%d,%.6e,%.6e,%g\n",
                  r.iteration, r.mass, r.momentum[0], r.momentum[1], r.momentum[2], r.ct, r.cf,
                  r.cp, r.pressure_iterations, r.turbulence[0], r.turbulence[1],
                  r.pressure_relaxation);
    csv += line;
  }
  std::string wcsv = "r_m,theta_rad,x_m,y_m,z_m,u,v,w\n";
  for (const auto& sm : wake.samples) {
    char line[256];
    std::snprintf(line, sizeof line, "%.6e,%.6f,%.6e,%.6e,%.6e,%.6f,%.6f,%.6f\n", sm.r, sm.theta,
                  sm.position.x(), sm.position.y(), sm.position.z(), sm.velocity.x(),
                  sm.velocity.y(), sm.velocity.z());
    wcsv += line;
  }
  write_text(dir / "residuals.csv", csv);
  write_text(dir / "wake.csv", wcsv);
  solver->write_vtk(dir / "fields.vts");
  write_text(dir / "forces.json", j.dump(2) + "\n");  // last: its presence marks a finished run
  std::printf(
      "C_T %.5e  C_F %.5e  C_P %.5e  1+k %.4f  iterations %d  converged %s  1-w_n %.4f  (%.1f s)\n",
      f.ct, f.cf, f.cp, f.ct / cf0, rep.total_iterations, rep.converged ? "yes" : "no",
      wake.mean_axial, wall);
}

}  // namespace

void add_rans_commands(CLI::App& app) {
  auto opts = std::make_shared<RansOptions>();
  CLI::App* cmd =
      app.add_subcommand("rans", "Double-body RANS towing solution on a structured .vts grid");
  cmd->add_option("grid", opts->grid, "structured grid (.vts with boundary tags)")->required();
  cmd->add_option("--rn", opts->rn, "Reynolds number U0 Lpp / nu (default 1e6)");
  cmd->add_option("--model", opts->model, "turbulence model: bl (Baldwin-Lomax), sst or laminar");
  cmd->add_option("--iterations", opts->iterations, "maximum iterations (default 2000)");
  cmd->add_option("--threads", opts->threads, "OpenMP threads (0 = all)");
  cmd->add_option("--pressure-relaxation", opts->pressure_relaxation,
                  "SIMPLEC pressure relaxation in (0, 1], used as given (default: automatic, 1 "
                  "until the continuity residual stalls, then 0.5; docs/rans.md)");
  cmd->add_option("--velocity-relaxation", opts->velocity_relaxation,
                  "momentum under-relaxation in (0, 1) (default 0.8): lower it where a run "
                  "diverges at the automatic pressure relaxation's floor");
  cmd->add_option(
      "--freeze-eddy-viscosity", opts->freeze_eddy_viscosity,
      "stop updating the eddy viscosity (Baldwin-Lomax, or SST's k and omega) from this "
      "iteration (0 = never)");
  cmd->add_option("--sst-tu", opts->sst_tu,
                  "SST free-stream turbulence intensity Tu on inflow/far field (default 0.01)");
  cmd->add_option("--sst-viscosity-ratio", opts->sst_viscosity_ratio,
                  "SST free-stream nu_t/nu on inflow/far field (default 10)");
  cmd->add_flag(
      "--implicit-symmetry", opts->implicit_symmetry,
      "symmetry faces' tangential momentum term implicit (default with sst; docs/rans.md)");
  cmd->add_flag("--lagged-symmetry", opts->lagged_symmetry,
                "symmetry faces' tangential momentum term lagged (default with bl and laminar)");
  cmd->add_option("-o,--output", opts->out, "output folder")->required();
  cmd->add_option("--rho", opts->rho, "density [kg/m^3] for forces in newtons (with --u0)");
  cmd->add_option("--u0", opts->u0, "model speed [m/s] for forces in newtons (with --rho)");
  cmd->add_option("--wake-x", opts->wake_x, "propeller plane x [m] (default 0.9825 Lpp)");
  cmd->add_option("--wake-y", opts->wake_y, "disk centre y [m] (default 0)");
  cmd->add_option("--wake-z", opts->wake_z, "disk centre z [m] (default -0.65 T)");
  cmd->add_option("--wake-radius", opts->wake_radius, "disk radius [m] (default 0.25 T)");
  cmd->add_option("--wake-hub", opts->wake_hub, "hub radius / disk radius (default 0.2)");
  cmd->callback([opts] { run_rans(*opts); });
}

}  // namespace hullopt::app
