#include "hullopt/study/pipeline.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/modify_hull.hpp"
#include "hullopt/zigzag/kijima.hpp"

// The CFD stages are wired when their modules are in the build (HULLOPT_STUDY_HAVE_<MODULE>, set
// by app/CMakeLists.txt) and have the entry points used here; otherwise they stay named seams.
#if defined(HULLOPT_STUDY_HAVE_GRIDGEN) && defined(HULLOPT_STUDY_HAVE_RANS) && \
    __has_include("hullopt/grid/hull_grid.hpp") && __has_include("hullopt/rans/solver.hpp")
#define HULLOPT_STUDY_CFD 1
#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/rans/solver.hpp"
#include "hullopt/study/streamlines.hpp"
#endif
#if defined(HULLOPT_STUDY_CFD) && defined(HULLOPT_STUDY_HAVE_SELFPROP) && \
    defined(HULLOPT_SELFPROP_HAVE_RANS) && __has_include("hullopt/selfprop/rans_flow.hpp")
#define HULLOPT_STUDY_SELFPROP 1
#include "hullopt/selfprop/powering.hpp"
#include "hullopt/selfprop/propeller.hpp"
#include "hullopt/selfprop/rans_flow.hpp"
#include "hullopt/selfprop/result_io.hpp"
#include "hullopt/selfprop/self_propulsion.hpp"
#endif
#include "hullopt/zigzag/toml_ship.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json quantities_json(const Quantities& q) {
  json j = json::object();
  for (const auto& [k, v] : q) j[k] = v;
  return j;
}

bool needs(const std::vector<Stage>& stages, Stage s) {
  for (Stage t : stages)
    if (t == s) return true;
  return false;
}

}  // namespace

DesignPoint design_from_vector(const StudyConfig& c, std::span<const double> x) {
  DesignPoint d{c.design.t.lower, c.design.dcp.lower, c.design.dlp.lower};
  std::size_t i = 0;
  for (auto [v, out] :
       {std::pair{&c.design.t, &d.t}, {&c.design.dcp, &d.dcp}, {&c.design.dlp, &d.dlp}}) {
    if (!v->free()) continue;
    if (i >= x.size()) throw std::invalid_argument("design vector too short");
    *out = x[i++];
  }
  if (i != x.size()) throw std::invalid_argument("design vector too long");
  return d;
}

std::vector<double> vector_from_design(const StudyConfig& c, const DesignPoint& d) {
  std::vector<double> x;
  if (c.design.t.free()) x.push_back(d.t);
  if (c.design.dcp.free()) x.push_back(d.dcp);
  if (c.design.dlp.free()) x.push_back(d.dlp);
  return x;
}

Parents load_parents(const StudyConfig& c) {
  Parents p;
  p.reference = c.reference_parent;
  for (const auto& s : c.parents) {
    app::HullOptions o;
    o.unit = s.unit;
    o.axes = s.axes;
    o.body = s.body;
    o.draft = s.draft;
    o.waterline = s.waterline;
    o.lpp = s.lpp;
    o.ap = s.ap;
    try {
      app::LoadedHull h = app::load_hull(s.file, o);
      h.hull.name = s.name;
      p.hydrostatics.push_back(nurbs::hydrostatics(h.hull));
      p.hulls.push_back(std::move(h.hull));
      p.names.push_back(s.name);
    } catch (const app::UserError& e) {
      throw StudyError(c.file.string() + ": parent '" + s.name + "': " + e.what());
    }
  }
  const double lpp = p.hulls[static_cast<std::size_t>(p.reference)].lpp;
  if (c.condition.lpp > 0.0 && std::abs(c.condition.lpp - lpp) > 1e-6 * lpp)
    throw StudyError(c.file.string() + ": condition.lpp = " + std::to_string(c.condition.lpp) +
                     " m, but the parents are " + std::to_string(lpp) +
                     " m long: scale the parents (parents.unit) or leave condition.lpp out");
  if (p.hulls.size() == 2) {
    try {
      nurbs::check_same_layout(p.hulls[0], p.hulls[1]);
    } catch (const nurbs::BlendError& e) {
      throw StudyError(c.file.string() + ": parents '" + p.names[0] + "' and '" + p.names[1] +
                       "' cannot be blended: " + e.what());
    }
  }
  return p;
}

std::vector<DesignPoint> parent_designs(const StudyConfig& c) {
  if (c.parents.size() == 1) return {DesignPoint{c.design.t.lower, 0.0, 0.0}};
  return {DesignPoint{0.0, 0.0, 0.0}, DesignPoint{1.0, 0.0, 0.0}};
}

std::vector<Stage> needed_stages(const StudyConfig& c) {
  std::vector<Stage> s{Stage::hydrostatics};
  auto add = [&](Stage t) {
    if (!needs(s, t)) s.push_back(t);
  };
  std::vector<std::string> names = c.objectives;
  for (const auto& k : c.constraints) names.push_back(k.quantity);
  bool zig = false, sp = false, tow = false;
  for (const auto& n : names) {
    const QuantityInfo* q = find_quantity(n);
    if (q == nullptr) continue;
    zig = zig || q->stage == Stage::zigzag;
    sp = sp || q->stage == Stage::selfprop;
    tow = tow || q->stage == Stage::towed;
  }
  if (c.manoeuvring.wake == "selfprop" && zig) sp = true;
  if (sp) tow = true;  // self-propulsion starts from the towed solution (and needs SFC's 1 + k)
  if (tow) add(Stage::towed);
  if (sp) add(Stage::selfprop);
  if (zig) add(Stage::zigzag);
  return s;
}

std::optional<std::string> stage_unavailable(const std::string& stage) {
#if !defined(HULLOPT_STUDY_CFD)
  if (stage == "grid" || stage == "towed")
    return "stage " + stage +
           " not available in this build (needs the grid generator, issue 4, and the RANS "
           "solver, issue 5)";
#endif
#if !defined(HULLOPT_STUDY_SELFPROP)
  if (stage == "selfprop")
    return std::string(
        "stage selfprop not available in this build (needs the self-propulsion module, issue 6, "
        "built with rans)");
#endif
  (void)stage;
  return std::nullopt;
}

// ---- stages --------------------------------------------------------------------------------

namespace {

nurbs::DesignLimits design_limits(const DesignSpace& space) {
  nurbs::DesignLimits l;
  l.dcp_max = space.dcp_max;
  l.dlp_max = space.dlp_max;
  l.half = space.body == "fore" ? nurbs::HalfBody::fore : nurbs::HalfBody::aft;
  l.allow_extrapolation = space.allow_extrapolation;
  return l;
}

nurbs::Parents modify_parents(const Parents& parents) {
  return {&parents.hulls[0], parents.hulls.size() == 2 ? &parents.hulls[1] : nullptr};
}

}  // namespace

nurbs::HullSurface modify_stage(const Parents& parents, const DesignSpace& space,
                                const DesignPoint& d) {
  nurbs::HullSurface hull;
  try {
    hull = nurbs::modify(modify_parents(parents), {d.t, d.dcp, d.dlp}, design_limits(space));
  } catch (const std::invalid_argument& e) {  // BlendError, ModifyError
    throw StageFailure("modify", e.what());
  }
  hull.name = "design";
  return hull;
}

ModifiedDesign modify_and_measure(const Parents& parents, const DesignSpace& space,
                                  const DesignPoint& d) {
  ModifiedDesign m;
  nurbs::DesignEvaluation e;
  try {
    e = nurbs::evaluate_design(
        modify_parents(parents), {d.t, d.dcp, d.dlp},
        nurbs::make_reference(parents.hulls[static_cast<std::size_t>(parents.reference)],
                              parents.reference_hydrostatics()),
        design_limits(space));
  } catch (const std::invalid_argument& ex) {  // BlendError, ModifyError: a design outside its box
    throw StageFailure("modify", ex.what());
  }
  m.rejected = e.rejected;
  m.q["section_order"] = e.constraints.section_order;
  if (e.hull) {
    m.hull = std::move(*e.hull);
    m.hull.name = "design";
    m.hydrostatics = e.hydrostatics;
    m.q["main_dimensions"] = e.constraints.main_dimensions;
  }
  return m;
}

Quantities hydrostatic_quantities(const nurbs::Hydrostatics& h, const nurbs::Hydrostatics& ref) {
  return {{"displacement", h.volume},
          {"displacement_ratio", h.volume / ref.volume},
          {"wetted_surface", h.wetted_surface},
          {"wetted_surface_ratio", h.wetted_surface / ref.wetted_surface},
          {"cb", h.cb},
          {"cp", h.cp},
          {"cp_aft", h.cp_aft},
          {"cp_fwd", h.cp_fwd},
          {"cm", h.cm},
          {"cwp", h.cwp},
          {"lcb", h.lcb / h.lpp}};
}

#if defined(HULLOPT_STUDY_CFD)
// The grid and the flow solver of one design, handed from the towed stage to self-propulsion.
struct CfdState {
  grid::StructuredGrid grid;
  std::unique_ptr<rans::Solver> solver;
};

namespace {

double model_speed(const StudyConfig& c, const nurbs::HullSurface& hull) {
  return c.condition.reynolds * c.condition.nu / hull.lpp;
}

json history_json(const std::vector<rans::IterationRecord>& h) {
  json j = json::array();
  for (const auto& r : h)
    j.push_back(
        {{"iteration", r.iteration}, {"mass", r.mass}, {"ct", r.ct}, {"cf", r.cf}, {"cp", r.cp}});
  return j;
}

// Limiting streamlines on the starboard side for the report: traced along the wall cells'
// velocity (parallel to the wall shear stress as the wall is approached), seeded on the station
// nearest x/Lpp 0.6 on every girth face, so they show the after body's flow from the parallel
// body on; each line as single-precision x, y, z arrays.
json limiting_streamlines_json(const grid::StructuredGrid& g, const rans::Solver& s) {
  const int nfi = g.ni - 1, nfj = g.nj - 1;
  // The k = 0 cells come first (i fastest, then j), one per wall face.
  const auto wall = s.cell_velocities().first(static_cast<std::size_t>(nfi) * nfj);
  int seed_i = 0;
  double nearest = HUGE_VAL;
  const int mid_j = nfj / 2;
  for (int i = 0; i < nfi; ++i) {
    const double x = 0.5 * (g.point(i, mid_j, 0).x() + g.point(i + 1, mid_j, 0).x()) / g.lpp;
    if (std::abs(x - 0.6) < nearest) {
      nearest = std::abs(x - 0.6);
      seed_i = i;
    }
  }
  std::vector<std::array<double, 2>> seeds;
  for (int j = 0; j < nfj; ++j) {
    const Eigen::Vector3d c = study::wall_point(g, seed_i + 0.5, j + 0.5);
    if (c.y() > 0) seeds.push_back({seed_i + 0.5, j + 0.5});
  }
  json lines = json::array();
  for (const auto& line : study::limiting_streamlines(g, wall, seeds)) {
    if (line.size() < 2) continue;
    std::vector<float> x, y, z;
    for (const auto& p : line) {
      x.push_back(static_cast<float>(p.x()));
      y.push_back(static_cast<float>(p.y()));
      z.push_back(static_cast<float>(p.z()));
    }
    lines.push_back({{"x", x}, {"y", y}, {"z", z}});
  }
  return lines;
}

// Surface pressure for the report's pictures: the starboard wall faces' corners (x, y, z) and
// C_p = 2 p / (rho U0^2) of the wall cell (p = 0 at the outlet; the wall-normal pressure
// gradient is neglected), as single-precision arrays to keep the file small; and the limiting
// streamlines.
json surface_json(const grid::StructuredGrid& g, const rans::Solver& s) {
  const auto p = s.cell_pressures();
  const auto dims = s.cell_dims();
  std::vector<float> x, y, z, cp;
  for (int j = 0; j < g.nj - 1; ++j)
    for (int i = 0; i < g.ni - 1; ++i) {
      if (g.tag(grid::Side::KMin, i, j) != grid::Boundary::Wall) continue;
      const std::array<Eigen::Vector3d, 4> c{g.point(i, j, 0), g.point(i + 1, j, 0),
                                             g.point(i + 1, j + 1, 0), g.point(i, j + 1, 0)};
      if (c[0].y() + c[1].y() + c[2].y() + c[3].y() < 0.0) continue;  // port: the mirror
      for (const auto& v : c) {
        x.push_back(static_cast<float>(v.x()));
        y.push_back(static_cast<float>(v.y()));
        z.push_back(static_cast<float>(v.z()));
      }
      cp.push_back(static_cast<float>(
          2.0 * p[static_cast<std::size_t>(i) +
                  static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(j)]));
    }
  return {{"lpp", g.lpp},
          {"note", "starboard wall faces: 4 corners each in x, y, z [m]; cp per face"},
          {"x", x},
          {"y", y},
          {"z", z},
          {"cp", cp},
          {"streamlines", limiting_streamlines_json(g, s)}};
}

// Nominal wake over the propeller disk for the report: polar samples of u/U0, v/U0, w/U0.
json wake_json(const rans::WakeField& w, const rans::WakeSpec& ws) {
  std::vector<float> r, theta, u, v, wz;
  for (const auto& smp : w.samples) {
    r.push_back(static_cast<float>(smp.r));
    theta.push_back(static_cast<float>(smp.theta));
    u.push_back(static_cast<float>(smp.velocity.x()));
    v.push_back(static_cast<float>(smp.velocity.y()));
    wz.push_back(static_cast<float>(smp.velocity.z()));
  }
  return {{"x", ws.x},
          {"y", ws.y},
          {"z", ws.z},
          {"radius", ws.radius},
          {"hub_radius", ws.hub_radius},
          {"radial", ws.radial},
          {"angular", ws.angular},
          {"mean_axial", w.mean_axial},
          {"r", r},
          {"theta", theta},
          {"u", u},
          {"v", v},
          {"w", wz}};
}

}  // namespace
#endif

#if defined(HULLOPT_STUDY_CFD)
namespace {
grid::GridSettings study_grid_settings(const StudyConfig& c, const nurbs::HullSurface& hull,
                                       const nurbs::Hydrostatics& h) {
  grid::GridSettings gs;
  const auto& g = c.grid;
  gs.cells = grid::cell_counts(g.level == "coarse" ? grid::GridLevel::Coarse
                               : g.level == "fine" ? grid::GridLevel::Fine
                                                   : grid::GridLevel::Medium);
  if (g.ni > 0) gs.cells.i = g.ni;
  if (g.nj > 0) gs.cells.j = g.nj;
  if (g.nk > 0) gs.cells.k = g.nk;
  gs.yplus = g.y_plus;
  gs.reynolds = c.condition.reynolds;
  gs.upstream = 0.75 * g.far_field;
  gs.downstream = g.far_field;
  gs.radius = 0.75 * g.far_field;
  gs.limits.min_jacobian = g.min_quality;
  const double lpp = hull.lpp;
  const double diameter = c.propeller.diameter > 0 ? c.propeller.diameter : 9.86 / 320.0 * lpp;
  gs.propeller = grid::PropellerDisk{
      c.propeller.x * lpp, c.propeller.z != 0 ? -c.propeller.z : -h.draft + 0.6 * diameter,
      diameter, c.propeller.hub_ratio * diameter};
  return gs;
}
}  // namespace
#endif

std::optional<StudyCapLayout> study_cap_layout(const StudyConfig& c, const Parents& parents) {
#if defined(HULLOPT_STUDY_CFD)
  const auto ref = static_cast<std::size_t>(parents.reference);
  try {
    const grid::CapLayout l = grid::cap_layout(
        parents.hulls[ref], study_grid_settings(c, parents.hulls[ref], parents.hydrostatics[ref]));
    return StudyCapLayout{l.bow_cells, l.stern_cells, l.bow_length, l.stern_length};
  } catch (const std::exception&) {
    return std::nullopt;  // the reference does not grid: each design gets the generator's choice
  }
#else
  (void)c, (void)parents;
  return std::nullopt;
#endif
}

TowedResult towed_stage(const StudyConfig& c, const nurbs::HullSurface& hull,
                        const nurbs::Hydrostatics& h, const fs::path& folder,
                        const std::atomic<bool>* cancel, std::optional<StudyCapLayout> cap_layout) {
#if defined(HULLOPT_STUDY_CFD)
  TowedResult out;
  auto state = std::make_shared<CfdState>();
  grid::GridSettings gs = study_grid_settings(c, hull, h);
  if (cap_layout)
    gs.cap_layout = grid::CapLayout{cap_layout->bow_cells, cap_layout->stern_cells,
                                    cap_layout->bow_length, cap_layout->stern_length};
  try {
    grid::HullGrid hg = grid::generate_hull_grid(hull, gs);
    auto report = grid::to_json(hg.report);
    report["cap_layout"] = {{"bow_cells", hg.cap_layout.bow_cells},
                            {"stern_cells", hg.cap_layout.stern_cells},
                            {"bow_length", hg.cap_layout.bow_length},
                            {"stern_length", hg.cap_layout.stern_length},
                            {"prescribed", gs.cap_layout.has_value()}};
    // How the grid was made where the plain layout failed (docs/grid.md).
    report["bow_cap_harmonic"] = hg.bow_cap_harmonic;
    report["stern_cap_harmonic"] = hg.stern_cap_harmonic;
    report["expansion_relaxed"] = hg.expansion_relaxed;
    write_file_atomic(folder / "grid.json", report.dump(2));
    state->grid = std::move(hg.grid);
  } catch (
      const std::exception& e) {  // GridError: the hull could not be gridded or failed the gate
    throw StageFailure("grid", e.what());
  }
  rans::Settings rs;
  rs.reynolds = c.condition.reynolds;
  rs.model = c.rans.turbulence == "laminar"       ? rans::TurbulenceModel::Laminar
             : c.rans.turbulence == "k-omega-sst" ? rans::TurbulenceModel::KOmegaSST
                                                  : rans::TurbulenceModel::BaldwinLomax;
  rs.max_iterations = c.rans.max_iterations;
  rs.residual_drop = c.rans.residual_drop;
  rs.force_tolerance = c.rans.force_tolerance;
  rs.threads = c.rans.threads;
  rs.pressure_relaxation = c.rans.pressure_relaxation;
  rs.eddy_viscosity_freeze = c.rans.freeze_eddy_viscosity;
  std::vector<rans::IterationRecord> history;
  bool converged = false;
  try {
    state->solver = std::make_unique<rans::Solver>(state->grid, rs);
    // In chunks, so that a timeout's cancel flag stops the solver between them.
    int done = 0;
    while (done < c.rans.max_iterations && !converged) {
      if (cancel != nullptr && cancel->load()) throw StageFailure("towed", "cancelled (timeout)");
      const auto rr = state->solver->run(std::min(100, c.rans.max_iterations - done));
      history.insert(history.end(), rr.history.begin(), rr.history.end());
      done += std::max(1, rr.iterations);
      converged = rr.converged;
    }
  } catch (const StageFailure&) {
    throw;
  } catch (const std::exception& e) {  // DivergenceError, SetupError
    throw StageFailure("towed", e.what());
  }
  const rans::Forces f = state->solver->forces();
  const double u0 = model_speed(c, hull);
  const double q = 0.5 * c.condition.rho * u0 * u0 * f.s0;
  const double cf0 = 0.075 / std::pow(std::log10(c.condition.reynolds) - 2.0, 2);  // ITTC-1957
  out.q["RT_tow"] = f.ct * q;
  out.q["CT_tow"] = f.ct;
  out.q["CF_tow"] = f.cf;
  out.q["form_factor"] = f.ct / cf0;
  rans::WakeSpec ws;
  ws.x = gs.propeller->x;
  ws.z = gs.propeller->z;
  ws.radius = 0.5 * gs.propeller->diameter;
  ws.hub_radius = 0.5 * gs.propeller->hub;
  try {
    const rans::WakeField wake = state->solver->nominal_wake(ws);
    out.q["1-wn"] = wake.mean_axial;
    out.fields["wake"] = wake_json(wake, ws);
  } catch (const std::exception& e) {
    throw StageFailure("towed", std::string("nominal wake: ") + e.what());
  }
  out.fields["surface"] = surface_json(state->grid, *state->solver);
  out.report = {{"converged", converged},
                {"iterations", history.size()},
                {"speed", u0},
                {"s0", f.s0},
                {"ct", f.ct},
                {"cf", f.cf},
                {"cp", f.cp},
                {"rt_tow", f.ct * q},
                // "auto" unless the study sets it; the value in use at the end and the
                // iteration at which the automatic rule dropped it (0: never).
                {"pressure_relaxation",
                 {{"mode", c.rans.pressure_relaxation ? "set" : "auto"},
                  {"final", state->solver->pressure_relaxation()},
                  {"dropped_at_iteration", state->solver->pressure_relaxation_drop()},
                  {"divergence_restarts", state->solver->divergence_restarts()}}},
                {"history", history_json(history)}};
  if (!converged) out.report["note"] = "not converged within rans.max_iterations";
  out.cfd = state;
  return out;
#else
  (void)c, (void)hull, (void)h, (void)folder, (void)cancel, (void)cap_layout;
  throw StageFailure("grid", stage_unavailable("grid")->substr(11));
#endif
}

SelfPropResult selfprop_stage(const StudyConfig& c, const nurbs::HullSurface& hull,
                              const nurbs::Hydrostatics& h, const TowedResult& towed,
                              const fs::path& folder) {
#if defined(HULLOPT_STUDY_SELFPROP)
  namespace sp = hullopt::selfprop;
  SelfPropResult out;
  try {
    sp::Propeller prop = sp::default_tanker_propeller(hull.lpp, h.draft);
    auto& g = prop.geometry;
    if (c.propeller.diameter > 0) g.diameter = c.propeller.diameter;
    g.hub_ratio = c.propeller.hub_ratio;
    g.blades = c.propeller.blades;
    g.ae_a0 = c.propeller.area_ratio;
    g.p_d = c.propeller.pitch_ratio;
    g.centre = Eigen::Vector3d(c.propeller.x * hull.lpp, 0.0,
                               c.propeller.z != 0 ? -c.propeller.z : -h.draft + 0.6 * g.diameter);
    if (c.propeller.model == "table") {
      prop.open_water =
          std::make_shared<sp::TabulatedOpenWater>(sp::read_open_water_csv(c.propeller.table));
      prop.name = "open-water table " + c.propeller.table.string();
    } else {
      prop.open_water = std::make_shared<sp::BSeriesOpenWater>(g.blades, g.ae_a0, g.p_d);
      prop.name = prop.open_water->describe();
    }
    sp::validate(g);
    sp::Conditions cond;
    cond.reynolds = c.condition.reynolds;
    cond.rho = c.condition.rho;
    cond.nu = c.condition.nu;
    cond.scale_ratio = c.condition.scale;
    cond.delta_cf = c.condition.delta_cf;
    sp::Settings s;
    s.towed_iterations = 50;  // the towed stage has converged the flow already
    s.iterations_per_update = c.selfprop.rans_iterations;
    s.max_updates = c.selfprop.max_iterations;
    s.force_tolerance = c.selfprop.thrust_tolerance;
    s.flow_tolerance = c.selfprop.flow_tolerance;
    s.flow_window = c.selfprop.flow_window;
    s.propeller_model = c.selfprop.propeller_model == "interactive"
                            ? sp::PropellerModel::Interactive
                            : sp::PropellerModel::Prescribed;
    s.induction = c.selfprop.propeller_induction == "vortex" ? sp::Induction::Vortex
                                                             : sp::Induction::Momentum;
    s.load_relaxation = c.selfprop.load_relaxation;
    sp::RansFlow flow(*towed.cfd->solver, towed.cfd->grid);
    const sp::SelfPropulsionResult r = sp::run_self_propulsion(flow, prop, cond, s);
    out.report = sp::to_json(r);
    if (!r.converged)
      throw StageFailure(
          "selfprop",
          fmt::format(
              "the ship point was not found within selfprop.max_iterations = {} propeller "
              "updates ({} RANS iterations): force balance (T - (R_T(SP) - SFC))/T {:+.2e}, "
              "next n correction {:+.2e}, R_T(SP)/K_T/K_Q spread {:.2e} over the last {} "
              "iterations; raise selfprop.max_iterations",
              s.max_updates, r.sp_iterations, r.balance_error, r.rate_change, r.flow_change,
              r.flow_window_iterations));
    out.q["DHP"] = r.factors.dhp_w;
    out.q["1-t"] = r.factors.one_minus_t;
    out.q["1-wT"] = r.factors.one_minus_wt;
    out.q["n"] = r.n;
    out.q["eta_D"] = r.factors.eta_d;
    out.q["RT_sp"] = r.rt_sp;
    (void)folder;
  } catch (const StageFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw StageFailure("selfprop", e.what());
  }
  return out;
#else
  (void)c, (void)hull, (void)h, (void)towed, (void)folder;
  throw StageFailure("selfprop", stage_unavailable("selfprop")->substr(15));
#endif
}

ZigzagOutput zigzag_stage(const StudyConfig& c, const nurbs::Hydrostatics& h,
                          const SelfPropResult* sp) {
  namespace zz = hullopt::zigzag;
  const auto& m = c.manoeuvring;
  zz::Ship reference;
  try {
    const fs::path p(m.reference_ship);
    if (p.has_extension() || m.reference_ship.find('/') != std::string::npos)
      reference = zz::read_ship_file(p.is_absolute() ? p : c.file.parent_path() / p);
    else
      reference = zz::builtin_ship(m.reference_ship);
  } catch (const std::exception& e) {
    throw StageFailure("zigzag", std::string("manoeuvring.reference_ship: ") + e.what());
  }
  ZigzagOutput out;
  try {
    zz::Ship ship =
        zz::ship_from_hull_form(zz::hull_form_from_hydrostatics(h), reference, "design");
    const bool use_sp = m.wake == "selfprop" || (m.wake == "auto" && sp != nullptr);
    if (use_sp) {
      if (sp == nullptr)
        throw StageFailure("zigzag",
                           "manoeuvring.wake = \"selfprop\" needs the self-propulsion stage");
      const double wt = sp->q.at("1-wT"), t = sp->q.at("1-t");
      ship = zz::with_self_propulsion(ship, 1.0 - wt, 1.0 - t, "study self-propulsion");
    }
    out.notes = ship.notes;
    const auto slash = m.test.find('/');
    const double delta = std::stod(m.test.substr(0, slash)),
                 psi = std::stod(m.test.substr(slash + 1));
    zz::SimOptions so;
    so.record = true;
    so.record_every = ship.L / ship.approach_speed / 20.0;
    out.result = zz::zigzag(ship, delta, psi, m.first_side, so);
  } catch (const StageFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw StageFailure("zigzag", e.what());
  }
  if (!out.result.complete)
    throw StageFailure("zigzag",
                       "the " + m.test + " zigzag did not complete (no second overshoot)");
  out.q["OSA"] = out.result.first_overshoot_deg;
  out.q["OSA2"] = out.result.second_overshoot_deg;
  return out;
}

double constraint_value(const ConstraintSpec& k, double q) {
  auto scaled = [](double diff, double bound) {
    return bound != 0.0 ? diff / std::abs(bound) : diff;
  };
  double g = -HUGE_VAL;
  if (k.min) g = std::max(g, scaled(*k.min - q, *k.min));
  if (k.max) g = std::max(g, scaled(q - *k.max, *k.max));
  // A design on its bound is feasible: SLSQP ends on an active bound up to rounding (the S-Opt's
  // displacement ratio 0.9979999999999943 for min 0.998, g = 5.7e-15), which must not make the
  // optimum infeasible. 1e-12 of the bound is far below any physical tolerance.
  if (g > 0.0 && g <= 1e-12) g = 0.0;
  return g;
}

json EvaluationResult::to_json() const {
  json j{{"status", status},
         {"computed", quantities_json(computed)},
         {"corrected", quantities_json(corrected)},
         {"objectives", objectives},
         {"constraints", constraints},
         {"stage_seconds", stage_seconds}};
  if (!failed_stage.empty()) j["failed_stage"] = failed_stage;
  if (!reason.empty()) j["reason"] = reason;
  return j;
}

void write_file_atomic(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    o << text;
    o.flush();
    if (!o) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

void write_hull_iges(const nurbs::HullSurface& hull, const fs::path& file) {
  iges::WriteOptions w;
  w.unit = iges::Unit::metre;
  w.description = app::ship_frame_description(hull.lpp, hull.draft);
  iges::write_iges(file, hull.patches, w);
}

// ---- the pipeline --------------------------------------------------------------------------

Pipeline::Pipeline(StudyConfig c, Parents p)
    : c_(std::move(c)), p_(std::move(p)), corr_(c_.correlations), stages_(needed_stages(c_)) {
  if (needs(stages_, Stage::towed)) cap_layout_ = study_cap_layout(c_, p_);
}

EvaluationResult Pipeline::evaluate(const DesignPoint& d, const fs::path& folder,
                                    const std::atomic<bool>* cancel) const {
  EvaluationResult r;
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder);
  std::ostringstream log;
  const auto t_all = std::chrono::steady_clock::now();
  log << "design T = " << d.t << ", dCp = " << d.dcp << ", dLp = " << d.dlp << "\n";
  auto check_cancel = [&] {
    if (cancel != nullptr && cancel->load()) throw StageFailure("cancel", "cancelled (timeout)");
  };
  auto timed = [&](const std::string& name, auto&& fn) {
    check_cancel();
    const auto t0 = std::chrono::steady_clock::now();
    log << "stage " << name << " ...\n";
    fn();
    r.stage_seconds[name] = seconds_since(t0);
    log << "stage " << name << " done in " << r.stage_seconds[name] << " s\n";
  };
  auto finish = [&] {
    r.stage_seconds["total"] = seconds_since(t_all);
    log << "status " << r.status << (r.reason.empty() ? "" : ": " + r.reason) << "\n";
    try {
      write_file_atomic(folder / "log.txt", log.str());
      write_file_atomic(folder / "result.json", r.to_json().dump(2));
    } catch (const std::exception&) {
      // The database row is the record; a missing artifact only costs the report a picture.
    }
  };
  try {
    nurbs::HullSurface hull;
    nurbs::Hydrostatics h;
    ModifiedDesign m;
    timed("modify", [&] { m = modify_and_measure(p_, c_.design, d); });
    r.computed.insert(m.q.begin(), m.q.end());
    if (!m.rejected.empty()) {
      // Sections would cross: no hull to measure; the section-order value says how far off.
      r.status = "infeasible";
      r.failed_stage = "modify";
      r.reason = "infeasible at the geometric gate: " + m.rejected;
      r.corrected = r.computed;
      finish();
      return r;
    }
    hull = std::move(m.hull);
    h = m.hydrostatics;
    try {
      write_hull_iges(hull, folder / "hull.igs");
    } catch (const std::exception& e) {
      log << "warning: hull.igs not written: " << e.what() << "\n";
    }
    timed("hydrostatics", [&] {
      if (!(h.volume > 0.0) || !std::isfinite(h.volume))
        throw StageFailure("hydrostatics", "the modified hull has no underwater volume");
      const Quantities q = hydrostatic_quantities(h, p_.reference_hydrostatics());
      r.computed.insert(q.begin(), q.end());
      write_file_atomic(folder / "hydrostatics.json", app::hydrostatics_json(h).dump(2));
    });
    // Geometric gate: a design that breaks a bound on a hydrostatic quantity stops here.
    if (c_.optimizer.gate_infeasible) {
      const Quantities q = corr_.apply(r.computed);
      std::string why;
      for (const auto& k : c_.constraints) {
        if (find_quantity(k.quantity)->stage != Stage::hydrostatics) continue;
        const double v = q.at(k.quantity);
        if (constraint_value(k, v) > 0.0) {
          std::ostringstream s;
          s << k.quantity << " = " << v << (k.min && v < *k.min ? " < min " : " > max ")
            << (k.min && v < *k.min ? *k.min : *k.max);
          why += (why.empty() ? "" : "; ") + s.str();
        }
      }
      if (!why.empty()) {
        r.status = "infeasible";
        r.failed_stage = "constraints";
        r.reason = "infeasible at the geometric gate: " + why;
        r.corrected = q;
        for (const auto& k : c_.constraints)
          if (q.contains(k.quantity))
            r.constraints.push_back(constraint_value(k, q.at(k.quantity)));
        finish();
        return r;
      }
    }
    std::optional<TowedResult> towed;
    std::optional<SelfPropResult> sp;
    if (needs(stages_, Stage::towed)) {
      timed("towed", [&] {
        towed = towed_stage(c_, hull, h, folder, cancel, cap_layout_);
        r.computed.insert(towed->q.begin(), towed->q.end());
        write_file_atomic(folder / "forces.json", towed->report.dump(2));
        for (const auto& [name, field] : towed->fields)
          write_file_atomic(folder / (name + ".json"), field.dump());
      });
    }
    if (needs(stages_, Stage::selfprop)) {
      timed("selfprop", [&] {
        sp = selfprop_stage(c_, hull, h, *towed, folder);
        r.computed.insert(sp->q.begin(), sp->q.end());
        write_file_atomic(folder / "selfprop.json", sp->report.dump(2));
        towed->cfd.reset();  // the flow field is not kept (memory)
      });
    }
    if (needs(stages_, Stage::zigzag)) {
      timed("zigzag", [&] {
        const ZigzagOutput z = zigzag_stage(c_, h, sp ? &*sp : nullptr);
        r.computed.insert(z.q.begin(), z.q.end());
        json j{{"test", c_.manoeuvring.test},
               {"first_overshoot_deg", z.result.first_overshoot_deg},
               {"second_overshoot_deg", z.result.second_overshoot_deg},
               {"period_s", z.result.period_s},
               {"rpm", z.result.rpm},
               {"notes", z.notes}};
        write_file_atomic(folder / "zigzag.json", j.dump(2));
        std::ostringstream csv;
        csv << "t_s,psi_deg,delta_deg\n";
        constexpr double deg = 180.0 / 3.14159265358979323846;
        for (const auto& s : z.result.history)
          csv << s.t << ',' << s.s.psi * deg << ',' << s.delta * deg << '\n';
        write_file_atomic(folder / "zigzag.csv", csv.str());
      });
    }
    timed("objectives", [&] {
      r.corrected = corr_.apply(r.computed);
      for (const auto& o : c_.objectives) r.objectives.push_back(r.corrected.at(o));
      for (const auto& k : c_.constraints)
        r.constraints.push_back(constraint_value(k, r.corrected.at(k.quantity)));
    });
  } catch (const StageFailure& e) {
    r.status = "failed";
    r.failed_stage = e.stage;
    r.reason = e.what();
  } catch (const std::exception& e) {
    r.status = "failed";
    r.failed_stage = "unknown";
    r.reason = e.what();
  }
  finish();
  return r;
}

}  // namespace hullopt::study
