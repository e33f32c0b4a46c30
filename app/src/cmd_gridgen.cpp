// hullopt grid …: the O-O grid around a hull, its quality report, VTS / Plot3D output, SVG
// pictures.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/grid/openfoam.hpp"
#include "hullopt/grid/svg.hpp"
#include "hullopt/grid/writers.hpp"
#include "hullopt/study/config.hpp"

namespace hullopt::app {
namespace {

struct GridOptions {
  std::string file, out, level = "medium", format, prop, picture, elliptic = "laplace",
                         cap_map = "auto", cap_rings;
  std::optional<long> cells;
  int picture_every = 1;
  double yplus = 1.0, reynolds = 3.11e6;
  bool report = false, json = false, fv_gate = true, expansion_relaxation = true;
};

grid::PropellerDisk parse_prop(const std::string& text) {
  std::istringstream in(text);
  grid::PropellerDisk d;
  char c1 = 0, c2 = 0, c3 = 0;
  if (!(in >> d.x >> c1 >> d.z >> c2 >> d.diameter >> c3 >> d.hub) || c1 != ',' || c2 != ',' ||
      c3 != ',' || !(d.diameter > 0) || d.hub < 0 || d.hub >= d.diameter)
    throw UserError(
        "--prop '" + text +
        "': give x,z,D,hub in metres (ship frame, 0 <= hub < D), e.g. 3.94,-0.18,0.124,0.022");
  return d;
}

void print_report(const grid::QualityReport& r) {
  std::printf("cells %zu   min scaled Jacobian %.4f   min volume %.3g m3   polar cells %zu\n",
              r.cells, r.min_jacobian, r.min_volume, r.polar_cells);
  std::printf(
      "wall-normal angle max %.2f deg, mean %.3f deg (waterline rows against the normal in z = 0; "
      "raw max %.2f deg, mean %.3f deg)   first-cell height %.4g m\n",
      r.max_wall_angle_deg, r.mean_wall_angle_deg, r.max_wall_angle_raw_deg,
      r.mean_wall_angle_raw_deg, r.first_cell_height);
  std::printf("max expansion ratio %.3f (%s)\n", r.max_expansion_ratio, r.max_expansion_at.c_str());
  std::printf(
      "finite volume: %zu faces with a non-positive pyramid (min pyramid/cell volume %.3g); "
      "non-orthogonality max %.2f deg, mean %.2f deg, %zu faces > 70 deg; min face flatness "
      "%.4f, max face warp %.2f deg\n",
      r.negative_pyramids, r.min_pyramid_ratio, r.max_non_orthogonality_deg,
      r.mean_non_orthogonality_deg, r.severe_non_orthogonal_faces, r.min_face_flatness,
      r.max_face_warp_deg);
  std::printf("finite-volume check (checkMesh's face pyramids): %s\n",
              r.fv_passed ? "passed" : "FAILED");
  for (const auto& f : r.fv_failures) std::printf("  %s\n", f.c_str());
  if (r.propeller_disk_cells) std::printf("propeller disk cells %zu\n", r.propeller_disk_cells);
  std::printf("gate: %s\n", r.passed ? "passed" : "FAILED");
  for (const auto& f : r.failures) std::printf("  %s\n", f.c_str());
}

}  // namespace

void add_grid_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "grid", "O-O structured grid around the underwater hull (both sides), with quality gate");
  auto o = std::make_shared<GridOptions>();
  auto hull_opts = std::make_shared<HullOptions>();
  cmd->add_option("FILE", o->file, "IGES hull file")->required();
  add_hull_options(*cmd, *hull_opts);
  auto* level =
      cmd->add_option(
             "--level", o->level,
             "Grid level: coarse | medium (~200k cells) | fine (ratio sqrt 2 per direction)")
          ->check(CLI::IsMember({"coarse", "medium", "fine"}));
  cmd->add_option("--cells", o->cells, "Total cell count instead of a level (medium proportions)")
      ->excludes(level);
  cmd->add_option("--yplus", o->yplus, "Target first-cell y+ (flat-plate estimate, ITTC-1957 C_F)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rn", o->reynolds, "Reynolds number U Lpp / nu")->check(CLI::PositiveNumber);
  cmd->add_option("--prop", o->prop,
                  "Propeller disk x,z,D,hub (m, ship frame): refine the grid there");
  cmd->add_option("--elliptic", o->elliptic,
                  "Elliptic step of the volume grid: laplace (index-space sweeps off near the "
                  "wall, default) | poisson (Poisson solver with wall control functions)")
      ->check(CLI::IsMember({"laplace", "poisson"}));
  cmd->add_option("--cap-map", o->cap_map,
                  "Polar cap layout: auto (as laid out; a harmonic map onto a half-disk only where "
                  "that grid fails the gate and the mapped one passes, default) | laid-out | "
                  "harmonic (caps whose waterline closes at the pole)")
      ->check(CLI::IsMember({"auto", "laid-out", "harmonic"}));
  cmd->add_option("--cap-rings", o->cap_rings,
                  "With --cap-map harmonic: ring spacing of the bow and the stern cap, BOW,STERN "
                  "each 'fractions' (even mean of the rows' arc-length fractions, default) or "
                  "'arc' (even mean arc length), e.g. arc,fractions")
      ->check(CLI::IsMember({"fractions,fractions", "arc,fractions", "fractions,arc", "arc,arc"}));
  cmd->add_flag("--report", o->report, "Print the quality report");
  cmd->add_flag("--json", o->json, "With --report: print the report as one JSON object");
  cmd->add_flag("--expansion-relaxation,!--no-expansion-relaxation", o->expansion_relaxation,
                "Where no candidate grid passes and one fails on its expansion ratio alone, even "
                "out its off-wall lines and keep it if it then passes (default on; docs/grid.md)");
  cmd->add_flag("--fv-gate,!--no-fv-gate", o->fv_gate,
                "Make the finite-volume check (OpenFOAM's face pyramids) part of the gate "
                "(default; --no-fv-gate leaves it out)");
  cmd->add_option("--format", o->format,
                  "Output format: vts | plot3d | openfoam (default from the -o extension: .xyz "
                  "plot3d, else vts; openfoam writes a simpleFoam case folder OUT)")
      ->check(CLI::IsMember({"vts", "plot3d", "openfoam"}));
  cmd->add_option("--picture", o->picture,
                  "Write SVG pictures into this folder: surface.svg (wall grid from the side and "
                  "from below), cut_midship.svg and cut_propeller.svg (volume-grid cuts; the "
                  "--prop x, else the study's default x/Lpp 0.98); written for a failing grid too");
  cmd->add_option("--picture-every", o->picture_every,
                  "In the pictures draw every N-th grid line (smaller files)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", o->out,
                  "Output grid file (.vts or .xyz), or the case folder with --format openfoam");
  cmd->callback([o, hull_opts] {
    if (o->json && !o->report) throw UserError("--json needs --report");
    if (o->out.empty() && !o->report && o->picture.empty())
      throw UserError("give -o GRID.vts (or --report to only check the grid, --picture DIR)");
    const LoadedHull loaded = load_hull(o->file, *hull_opts);
    grid::GridSettings s;
    try {
      s.cells = o->cells ? grid::cell_counts(*o->cells)
                         : grid::cell_counts(o->level == "coarse" ? grid::GridLevel::Coarse
                                             : o->level == "fine" ? grid::GridLevel::Fine
                                                                  : grid::GridLevel::Medium);
    } catch (const grid::GridError& e) {
      throw UserError(std::string("--cells: ") + e.what());
    }
    s.yplus = o->yplus;
    s.reynolds = o->reynolds;
    s.elliptic =
        o->elliptic == "poisson" ? grid::EllipticMethod::Poisson : grid::EllipticMethod::Laplace;
    s.limits.face_pyramids_in_gate = o->fv_gate;
    s.expansion_relaxation = o->expansion_relaxation;
    s.cap_map = o->cap_map == "harmonic"   ? grid::CapMap::Harmonic
                : o->cap_map == "laid-out" ? grid::CapMap::LaidOut
                                           : grid::CapMap::HarmonicWhereLaidOutFails;
    if (!o->cap_rings.empty()) {
      if (s.cap_map != grid::CapMap::Harmonic)
        throw UserError("--cap-rings needs --cap-map harmonic (auto tries every spacing itself)");
      const auto comma = o->cap_rings.find(',');
      auto spacing = [](const std::string& w) {
        return w == "arc" ? grid::CapRingSpacing::MeanArcLength
                          : grid::CapRingSpacing::RowFractions;
      };
      s.cap_rings = {spacing(o->cap_rings.substr(0, comma)),
                     spacing(o->cap_rings.substr(comma + 1))};
    }
    if (!o->prop.empty()) s.propeller = parse_prop(o->prop);
    grid::HullGrid g;
    try {
      g = grid::build_hull_grid_unchecked(loaded.hull, s);
    } catch (const grid::GridError& e) {
      throw UserError(o->file + ": " + e.what());
    }
    if (o->report) {
      if (o->json) {
        nlohmann::json j = grid::to_json(g.report);
        j["file"] = o->file;
        j["ni"] = g.grid.ni;
        j["nj"] = g.grid.nj;
        j["nk"] = g.grid.nk;
        j["bow_cap"] = g.bow_cap_harmonic ? "harmonic" : "laid out";
        j["stern_cap"] = g.stern_cap_harmonic ? "harmonic" : "laid out";
        auto rings = [](grid::CapRingSpacing r) {
          return r == grid::CapRingSpacing::MeanArcLength ? "mean arc length" : "row fractions";
        };
        if (g.bow_cap_harmonic) j["bow_cap_rings"] = rings(g.cap_rings.bow);
        if (g.stern_cap_harmonic) j["stern_cap_rings"] = rings(g.cap_rings.stern);
        j["expansion_relaxed"] = g.expansion_relaxed;
        std::cout << j.dump(2) << '\n';
      } else {
        print_report(g.report);
        std::printf("caps: bow %s, stern %s\n", g.bow_cap_harmonic ? "harmonic map" : "as laid out",
                    g.stern_cap_harmonic ? "harmonic map" : "as laid out");
        if (g.expansion_relaxed)
          std::printf("off-wall expansion ratios evened out (the grid passes only with them)\n");
      }
    }
    if (!o->picture.empty()) {  // before the gate: a failing grid's pictures show where it fails
      grid::PictureOptions pic;
      pic.stride = o->picture_every;
      pic.propeller = s.propeller;
      pic.title = loaded.hull.name + " · " +
                  (o->cells ? "--cells " + std::to_string(*o->cells) : "level " + o->level) +
                  " · " + std::to_string(s.cells.i) + " × " + std::to_string(s.cells.j) + " × " +
                  std::to_string(s.cells.k) + " = " + std::to_string(g.grid.cell_count()) +
                  " cells · quality gate " + (g.report.passed ? "passed" : "FAILED");
      // Without --prop the grid has no propeller refinement; the cut is then at the study's
      // default disk position (study::PropellerSpec::x).
      const double x_default = study::PropellerSpec{}.x;
      const double x_prop = s.propeller ? s.propeller->x : x_default * g.grid.lpp;
      const std::string what = s.propeller
                                   ? std::string("the propeller plane (--prop)")
                                   : fmt::format(
                                         "the propeller plane (the study's default x/Lpp {:g}; no "
                                         "--prop, so no propeller refinement)",
                                         x_default);
      try {
        const auto files = grid::write_grid_pictures(g.grid, o->picture, x_prop, pic, what);
        if (!o->json)
          for (const auto& f : files) std::printf("wrote %s\n", f.string().c_str());
      } catch (const grid::GridError& e) {
        throw UserError(std::string("--picture: ") + e.what());
      }
    }
    if (!g.report.passed) {  // never write a grid that fails the gate
      std::ostringstream msg;
      msg << o->file << ": the grid fails the quality gate; nothing written";
      for (const auto& f : g.report.failures) msg << "\n  " << f;
      throw UserError(msg.str());
    }
    if (o->out.empty()) return;
    std::string format = o->format;
    if (format.empty())
      format = std::filesystem::path(o->out).extension() == ".xyz" ? "plot3d" : "vts";
    try {
      if (format == "plot3d") {
        grid::write_plot3d(g.grid, o->out);
      } else if (format == "openfoam") {
        grid::OpenFoamFlow flow;
        flow.reynolds = o->reynolds;
        const auto pm = grid::write_openfoam_case(g.grid, o->out, flow);
        if (!o->json) {
          std::printf(
              "wrote the simpleFoam case %s (k-omega SST, Rn %.4g); polyMesh: %zu points, %zu "
              "cells, %zu faces (%zu internal); "
              "%zu polar points merged, %zu zero-area faces dropped; patches",
              o->out.c_str(), flow.reynolds, pm.points, pm.cells, pm.faces, pm.internal_faces,
              pm.merged_points, pm.collapsed_faces);
          for (const auto& [name, n] : pm.patches) std::printf(" %s %zu", name.c_str(), n);
          std::printf("\n");
        }
        return;
      } else {
        grid::write_vts(g.grid, o->out);
      }
    } catch (const grid::GridError& e) {
      throw UserError(e.what());
    }
    if (!o->json)
      std::printf("wrote %s (%dx%dx%d points, %s)\n", o->out.c_str(), g.grid.ni, g.grid.nj,
                  g.grid.nk, format.c_str());
  });
}

}  // namespace hullopt::app
