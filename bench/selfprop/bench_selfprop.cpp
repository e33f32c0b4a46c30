// Self-propulsion of a generated tanker parent at the study's settings (examples/tanker-stern:
// coarse O-O grid, Baldwin-Lomax at the solver's defaults, Rn 3.11e6, λ 80), and the
// iteration error of DHP. The towed flow is run as the study runs it (until the solver's own
// steady-state test passes), then from that state
//   1. the loop with the given settings (what the study gets),
//   2. the loop stopped by force balance and rate alone (flow_tolerance off), as it used to be,
//   3. a long loop (--reference-iterations self-propelled iterations, the solver's own stop test
//      off, tolerances tight) whose per-update history gives DHP, 1 − t, 1 − w_T, n against the
//      self-propelled iteration budget,
//   4. the same after the towed flow was continued to --towed-reference iterations: the
//      reference all DHP errors are given against.
// Usage: bench_selfprop [--stern 0..1] [--level coarse|medium|fine] [--per-update N]
//   [--max-updates N] [--flow-tolerance X] [--flow-window N] [--reference-iterations N]
//   [--towed-reference N] [--threads N] [--csv FILE] [--only-full 1 (only 4)]
//   [--cost-only 1 (towed, then the study loop with the prescribed and the interactive force)]
//   [--pressure-relaxation X (1)] [--eddy-viscosity-freeze N (0: never)]
// Figures: docs/selfprop.md (Iteration error of DHP on the tanker parents).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "hullopt/grid/hull_grid.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/rans/solver.hpp"
#include "hullopt/selfprop/rans_flow.hpp"
#include "hullopt/selfprop/self_propulsion.hpp"

namespace sp = hullopt::selfprop;
namespace grid = hullopt::grid;
using Clock = std::chrono::steady_clock;

namespace {

// The towed state in a file, so that the slow medium-grid diagnoses start from it (raw doubles
// of this build; not a format for anything else).
template <class T>
void put(std::ofstream& o, const std::vector<T>& v) {
  const std::size_t n = v.size();
  o.write(reinterpret_cast<const char*>(&n), sizeof n);
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get(std::ifstream& i, std::vector<T>& v) {
  std::size_t n = 0;
  i.read(reinterpret_cast<char*>(&n), sizeof n);
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
void save_state(const std::string& path, const hullopt::rans::State& st) {
  std::ofstream o(path, std::ios::binary);
  put(o, st.velocity);
  put(o, st.pressure);
  put(o, st.eddy_viscosity);
  put(o, st.turbulent_kinetic_energy);
  put(o, st.specific_dissipation);
  for (const auto& f : st.face_flux) put(o, f);
  o.write(reinterpret_cast<const char*>(st.residual_scale.data()), sizeof st.residual_scale);
  o.write(reinterpret_cast<const char*>(st.turbulence_scale.data()), sizeof st.turbulence_scale);
  o.write(reinterpret_cast<const char*>(&st.iterations), sizeof st.iterations);
  put(o, st.history);
}
hullopt::rans::State load_state(const std::string& path) {
  std::ifstream i(path, std::ios::binary);
  if (!i) throw std::runtime_error("cannot read " + path);
  hullopt::rans::State st;
  get(i, st.velocity);
  get(i, st.pressure);
  get(i, st.eddy_viscosity);
  get(i, st.turbulent_kinetic_energy);
  get(i, st.specific_dissipation);
  for (auto& f : st.face_flux) get(i, f);
  i.read(reinterpret_cast<char*>(st.residual_scale.data()), sizeof st.residual_scale);
  i.read(reinterpret_cast<char*>(st.turbulence_scale.data()), sizeof st.turbulence_scale);
  i.read(reinterpret_cast<char*>(&st.iterations), sizeof st.iterations);
  get(i, st.history);
  return st;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Factors {
  double one_minus_t = 0, one_minus_wt = 0, dhp = 0;
};

Factors factors_of(const sp::Propeller& p, const sp::SelfPropulsionResult& r,
                   const sp::UpdateRecord& u) {
  try {
    const auto f = sp::propulsive_factors(*p.open_water, u.kt, u.kq, u.n, r.diameter, r.speed,
                                          r.rt_tow, r.sfc, u.thrust, u.torque);
    return {f.one_minus_t, f.one_minus_wt, f.dhp_w};
  } catch (const std::exception&) {
    return {};
  }
}

void print_result(const char* label, const sp::SelfPropulsionResult& r, double wall,
                  double dhp_ref) {
  fmt::print(
      "{:<14} converged {:<5} {:5d} SP its {:3d} updates {:6.1f} s | n {:.5f} J {:.4f} "
      "1-t {:.4f} 1-wT {:.4f} DHP {:.5f} W ({:+.2f} % vs ref) | balance {:+.1e} dn/n {:+.1e} "
      "flow spread {:.1e} over {} its\n",
      label, r.converged, r.sp_iterations, r.updates, wall, r.n, r.j, r.factors.one_minus_t,
      r.factors.one_minus_wt, r.factors.dhp_w, 100.0 * (r.factors.dhp_w / dhp_ref - 1.0),
      r.balance_error, r.rate_change, r.flow_change, r.flow_window_iterations);
}

// The flow adapter with every iteration's C_T kept (the loop itself sees only update ends).
class RecordingFlow final : public sp::FlowModel {
 public:
  RecordingFlow(hullopt::rans::Solver& s, const grid::StructuredGrid& g) : inner_(s, g) {}
  std::span<const Eigen::Vector3d> cell_centres() const override { return inner_.cell_centres(); }
  std::span<const double> cell_volumes() const override { return inner_.cell_volumes(); }
  std::span<const Eigen::Vector3d> cell_half_extents() const override {
    return inner_.cell_half_extents();
  }
  std::span<const Eigen::Vector3d> cell_velocities() const override {
    return inner_.cell_velocities();
  }
  void set_body_force(std::vector<Eigen::Vector3d> f) override {
    inner_.set_body_force(std::move(f));
  }
  sp::FlowStep iterate(int n) override {
    const auto r = inner_.solver().run(n);
    for (const auto& h : r.history) ct.push_back(h.ct);
    return {r.iterations, r.converged};
  }
  double resistance_coefficient() const override { return inner_.resistance_coefficient(); }
  double wetted_surface() const override { return inner_.wetted_surface(); }
  double reference_length() const override { return inner_.reference_length(); }
  std::vector<double> ct;

 private:
  sp::RansFlow inner_;
};

// Where does an unsettled loop come from? From the converged towed state:
//   A. the loop (given settings, solver stop test off, its stop test off) over `its` SP
//      iterations: per update n, J, T, R_T(SP), K_T, K_Q and every iteration's C_T;
//   B. the same flow with the loop's last load frozen (T, Q fixed, no updates) for `its`
//      iterations: C_T and the disk-mean axial velocity per iteration. If B settles and A does
//      not, the oscillation is the coupling of the load updates, not the flow.
int run_diagnosis(hullopt::rans::Solver& solver, const hullopt::rans::RunReport& towed,
                  const hullopt::rans::State& towed_state, const grid::StructuredGrid& g,
                  const sp::Propeller& prop, const sp::Conditions& c, sp::Settings ss, int its,
                  int freeze_after) {
  const std::size_t nt = towed.history.size();
  fmt::print(
      "towed C_T, last 150 iterations: min {:.6g} max {:.6g}\n",
      [&] {
        double v = 1e300;
        for (std::size_t i = nt > 150 ? nt - 150 : 0; i < nt; ++i)
          v = std::min(v, towed.history[i].ct);
        return v;
      }(),
      [&] {
        double v = -1e300;
        for (std::size_t i = nt > 150 ? nt - 150 : 0; i < nt; ++i)
          v = std::max(v, towed.history[i].ct);
        return v;
      }());
  hullopt::rans::Settings rl = solver.settings();
  rl.residual_drop = 1e-300;
  hullopt::rans::Solver sv(g, rl);
  sv.set_state(towed_state);
  RecordingFlow flow(sv, g);
  sp::Settings sa = ss;
  sa.force_tolerance = 1e-9;
  sa.rate_tolerance = 1e-9;
  sa.flow_tolerance = 1e-9;
  sa.max_updates = (freeze_after > 0 ? freeze_after : its) / ss.iterations_per_update;
  auto t0 = Clock::now();
  const auto r = sp::run_self_propulsion(flow, prop, c, sa);
  fmt::print("A. loop, {} SP iterations, {:.1f} s\n", r.sp_iterations, seconds_since(t0));
  fmt::print("{:>6} {:>8} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}\n", "SP its", "n", "J", "T",
             "R_SP", "KT", "10KQ", "VA", "balance");
  for (const auto& u : r.history)
    fmt::print("{:6d} {:8.5f} {:7.5f} {:8.5f} {:8.5f} {:8.5f} {:8.5f} {:8.5f} {:+9.2e}\n",
               u.flow_iterations, u.n, u.j, u.thrust, u.rt_sp, u.kt, 10 * u.kq, u.va,
               u.residual / u.thrust);
  const std::size_t skip = flow.ct.size() - static_cast<std::size_t>(r.sp_iterations);
  fmt::print("A. C_T per iteration (every 5th):");
  for (std::size_t i = skip; i < flow.ct.size(); i += 5)
    fmt::print("{}{:.6g}", (i - skip) % 50 == 0 ? "\n" : " ", flow.ct[i]);
  fmt::print("\n");

  // B. the last load frozen (from the towed state, or with --freeze-after from the loop's end).
  const auto& geo = prop.geometry;
  if (freeze_after <= 0) sv.set_state(towed_state);
  const sp::DiskCells disk = sp::find_disk_cells(
      geo, ss.disk_thickness_ratio * geo.diameter,
      sp::CellSet{flow.cell_centres(), flow.cell_volumes(), flow.cell_half_extents()},
      ss.disk_samples);
  const sp::BodyForce bf =
      sp::hough_ordway_body_force(geo, disk, flow.cell_centres().size(), flow.cell_centres(),
                                  flow.cell_volumes(), r.thrust, r.torque);
  const double to_nd = r.lpp / (r.rho * r.speed * r.speed);
  std::vector<Eigen::Vector3d> f(bf.density.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = bf.density[i] * to_nd;
  sv.set_body_force(std::move(f));
  fmt::print(
      "B. load frozen at T {:.5f} N, Q {:.5f} N m: C_T, disk-mean u_t per iteration "
      "(every 5th)",
      r.thrust, r.torque);
  t0 = Clock::now();
  const int frozen = freeze_after > 0 ? its - freeze_after : its;
  for (int i = 0; i < frozen; ++i) {
    const auto rr = sv.run(1);
    if (i % 5 == 0)
      fmt::print("{}{:.6g}/{:.5f}", i % 50 == 0 ? "\n" : " ", rr.history.back().ct,
                 sp::disk_mean_axial_velocity(geo, disk, sv.cell_velocities()));
  }
  fmt::print("\nB. {:.1f} s\n", seconds_since(t0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double stern = 0.0;
  std::string level = "coarse", csv;
  sp::Settings ss;  // the module defaults unless given
  int reference_iterations = 1000, towed_reference = 1000, threads = 2;
  bool only_full = false;  // --only-full 1: skip 1–3, only the towed continuation and 4
  bool cost_only = false;  // --cost-only 1: towed, then the study loop with each body force
  int diagnose = 0;        // --diagnose N: the loop's histories over N SP iterations (below)
  std::string model_name = "both";
  std::string save_towed, load_towed;  // --save-towed / --load-towed FILE: the towed state
  bool verbose = false;                // --verbose 1: the loop's progress line per update
  double pressure_relaxation = 1.0;  // --pressure-relaxation X (the study's default)
  int eddy_freeze = 0;                // --eddy-viscosity-freeze N (0: never, the study's default)
  int freeze_after = 0;  // --freeze-after N (with --diagnose): load frozen after N SP iterations //
                         // --propeller-model prescribed|interactive|both (cost-only)
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a], v = argv[a + 1];
    if (k == "--stern")
      stern = std::atof(v.c_str());
    else if (k == "--level")
      level = v;
    else if (k == "--per-update")
      ss.iterations_per_update = std::atoi(v.c_str());
    else if (k == "--max-updates")
      ss.max_updates = std::atoi(v.c_str());
    else if (k == "--flow-tolerance")
      ss.flow_tolerance = std::atof(v.c_str());
    else if (k == "--flow-window")
      ss.flow_window = std::atoi(v.c_str());
    else if (k == "--reference-iterations")
      reference_iterations = std::atoi(v.c_str());
    else if (k == "--only-full")
      only_full = v == "1";
    else if (k == "--cost-only")
      cost_only = v == "1";
    else if (k == "--diagnose")
      diagnose = std::atoi(v.c_str());
    else if (k == "--propeller-model")
      model_name = v;
    else if (k == "--load-relaxation")
      ss.load_relaxation = std::atof(v.c_str());
    else if (k == "--save-towed")
      save_towed = v;
    else if (k == "--load-towed")
      load_towed = v;
    else if (k == "--verbose")
      verbose = v == "1";
    else if (k == "--pressure-relaxation")
      pressure_relaxation = std::atof(v.c_str());
    else if (k == "--eddy-viscosity-freeze")
      eddy_freeze = std::atoi(v.c_str());
    else if (k == "--freeze-after")
      freeze_after = std::atoi(v.c_str());
    else if (k == "--towed-reference")
      towed_reference = std::atoi(v.c_str());
    else if (k == "--threads")
      threads = std::atoi(v.c_str());
    else if (k == "--csv")
      csv = v;
    else {
      std::cerr << "bench_selfprop: unknown option " << k << '\n';
      return 2;
    }
  }
  const double rn = 3.11e6, nu = 1.0e-6, rho = 1000.0;  // examples/tanker-stern [condition]

  hullopt::nurbs::TankerParameters tp;
  tp.stern = stern;
  const hullopt::nurbs::HullSurface hull = hullopt::nurbs::generate_tanker(tp);
  // The propeller as the study pipeline sets it up ([propeller] of quick.toml).
  sp::Propeller prop = sp::default_tanker_propeller(hull.lpp, hull.draft);
  auto& g = prop.geometry;
  g.hub_ratio = 0.167;
  g.blades = 4;
  g.ae_a0 = 0.431;
  g.p_d = 0.7212;
  g.centre = Eigen::Vector3d(0.98 * hull.lpp, 0.0, -hull.draft + 0.6 * g.diameter);
  prop.open_water = std::make_shared<sp::BSeriesOpenWater>(g.blades, g.ae_a0, g.p_d);
  prop.name = prop.open_water->describe();

  grid::GridSettings gs;  // as app/src/study/pipeline.cpp builds them ([grid] defaults)
  gs.cells = grid::cell_counts(level == "coarse" ? grid::GridLevel::Coarse
                               : level == "fine" ? grid::GridLevel::Fine
                                                 : grid::GridLevel::Medium);
  gs.yplus = 1.0;
  gs.reynolds = rn;
  gs.upstream = 1.5;
  gs.downstream = 2.0;
  gs.radius = 1.5;
  gs.limits.min_jacobian = 0.0;
  gs.propeller =
      grid::PropellerDisk{g.centre.x(), g.centre.z(), g.diameter, g.diameter * g.hub_ratio};
  auto t0 = Clock::now();
  const auto hg = grid::generate_hull_grid(hull, gs);
  fmt::print("tanker stern {:.2f}, {} grid {} cells ({:.1f} s), Rn {:.3g}, D {:.4f} m\n", stern,
             level, hg.grid.cell_count(), seconds_since(t0), rn, g.diameter);

  hullopt::rans::Settings rs;  // [rans] of the study
  rs.reynolds = rn;
  rs.model = hullopt::rans::TurbulenceModel::BaldwinLomax;
  rs.max_iterations = 800;
  rs.pressure_relaxation = pressure_relaxation;
  rs.eddy_viscosity_freeze = eddy_freeze;
  rs.threads = threads;
  fmt::print("Baldwin-Lomax, pressure relaxation {:g}, eddy viscosity frozen at {} (0: never)\n",
             pressure_relaxation, rs.eddy_viscosity_freeze);
  hullopt::rans::Solver solver(hg.grid, rs);
  t0 = Clock::now();
  hullopt::rans::RunReport towed;
  if (!load_towed.empty()) {
    solver.set_state(load_state(load_towed));
    towed.iterations = solver.state().iterations;
    towed.history = solver.state().history;
    towed.converged = true;
  } else {
    towed = solver.run(800);
  }
  if (!save_towed.empty()) save_state(save_towed, solver.state());
  const double t_towed = seconds_since(t0);
  fmt::print("towed: {} iterations (converged {}), {:.1f} s, C_T {:.6g}\n", towed.iterations,
             towed.converged, t_towed, solver.forces().ct);
  const hullopt::rans::State towed_state = solver.state();

  sp::Conditions c;
  c.reynolds = rn;
  c.rho = rho;
  c.nu = nu;
  c.scale_ratio = 80.0;
  auto run = [&](hullopt::rans::Solver& sv, const hullopt::rans::State& from, const sp::Settings& s,
                 double& wall) {
    sv.set_state(from);
    sp::RansFlow flow(sv, hg.grid);
    const auto start = Clock::now();
    auto r = sp::run_self_propulsion(flow, prop, c, s, [&](const std::string& m) {
      if (!verbose) return;
      fmt::print("  {}\n", m);
      std::fflush(stdout);
    });
    wall = seconds_since(start);
    return r;
  };

  // 1. The study: the given settings from the study's towed state; 2. force balance only.
  ss.towed_iterations = 50;  // as the pipeline: the towed flow is converged already
  if (diagnose > 0)
    return run_diagnosis(solver, towed, towed_state, hg.grid, prop, c, ss, diagnose, freeze_after);
  if (cost_only) {
    // Cost of one self-propulsion evaluation against the towing one it starts from, with the
    // prescribed and the interactive body force (same towed state, same settings).
    for (const auto model : {sp::PropellerModel::Prescribed, sp::PropellerModel::Interactive}) {
      if ((model_name == "prescribed" && model != sp::PropellerModel::Prescribed) ||
          (model_name == "interactive" && model != sp::PropellerModel::Interactive))
        continue;
      sp::Settings sm = ss;
      sm.propeller_model = model;
      double wall = 0.0;
      const sp::SelfPropulsionResult r = run(solver, towed_state, sm, wall);
      const char* name = model == sp::PropellerModel::Interactive ? "interactive" : "prescribed";
      print_result(name, r, wall, r.factors.dhp_w);
      fmt::print(
          "{}: {} SP iterations ({} towed-check), {:.1f} s = {:.2f} x the towing wall time, "
          "{:.2f} x its iterations; K_T {:.4f} 10K_Q {:.4f} eta_R {:.4f} 1-w_e {:.4f}\n",
          name, r.sp_iterations, r.towed_iterations, wall, wall / t_towed,
          static_cast<double>(r.sp_iterations + r.towed_iterations) / towed.iterations, r.kt,
          10 * r.kq, r.factors.eta_r, r.one_minus_we);
    }
    return 0;
  }
  double w_study = 0, w_balance = 0, w_ref = 0, w_full = 0;
  sp::SelfPropulsionResult r_study, r_balance, r_ref;
  if (!only_full) r_study = run(solver, towed_state, ss, w_study);
  sp::Settings sb = ss;
  sb.flow_tolerance = 1.0;
  if (!only_full) {
    r_balance = run(solver, towed_state, sb, w_balance);
    // Printed now (the references take long); errors against the reference come at the end.
    print_result("study", r_study, w_study, r_study.factors.dhp_w);
    print_result("balance-only", r_balance, w_balance, r_study.factors.dhp_w);
  }

  // References on a solver that never stops by itself (its own steady-state test off), so that
  // every update runs its iterations: 3. from the study's towed state, reference_iterations
  // self-propelled iterations; 4. the towed flow continued to towed_reference iterations first.
  hullopt::rans::Settings rl = rs;
  rl.residual_drop = 1e-300;
  hullopt::rans::Solver long_solver(hg.grid, rl);
  sp::Settings sr = ss;
  sr.force_tolerance = 1e-7;
  sr.rate_tolerance = 1e-8;
  sr.flow_tolerance = 1e-8;
  sr.towed_iterations = 0;
  sr.max_updates = reference_iterations / ss.iterations_per_update;
  if (!only_full) r_ref = run(long_solver, towed_state, sr, w_ref);

  long_solver.set_state(towed_state);
  long_solver.set_body_force({});  // the state does not carry the force: the last loop's is on
  fmt::print("towed flow continued (C_T):");
  for (int done = towed.iterations; done < towed_reference;) {
    const int chunk = std::min(100, towed_reference - done);
    (void)long_solver.run(chunk);
    done += chunk;
    fmt::print(" {} {:.6g}", done, long_solver.forces().ct);
  }
  fmt::print("\n");
  const hullopt::rans::State long_towed = long_solver.state();
  const auto r_full = run(long_solver, long_towed, sr, w_full);

  const double dhp_ref = r_full.factors.dhp_w;
  fmt::print(
      "settings: {} its/update, max {} updates, force tol {:g}, rate tol {:g}, flow tol {:g} over "
      "{} its\n",
      ss.iterations_per_update, ss.max_updates, ss.force_tolerance, ss.rate_tolerance,
      ss.flow_tolerance, ss.flow_window);
  for (const sp::SelfPropulsionResult* r :
       {static_cast<const sp::SelfPropulsionResult*>(&r_study), &r_full}) {
    if (r->history.empty()) continue;
    fmt::print("R_T(Tow) {:.5f} N (C_T {:.6g}), SFC {:.5f} N, 1-w_n {:.4f}, U {:.4f} m/s\n",
               r->rt_tow, r->ct_tow, r->sfc, r->one_minus_wn, r->speed);
  }
  fmt::print("DHP errors against the last line (towed {} + {} self-propelled iterations)\n",
             towed_reference, reference_iterations);
  if (!only_full) {
    print_result("study", r_study, w_study, dhp_ref);
    print_result("balance-only", r_balance, w_balance, dhp_ref);
    print_result("long SP", r_ref, w_ref, dhp_ref);
  }
  print_result("long tow+SP", r_full, w_full, dhp_ref);

  // DHP and the propulsive factors against the self-propelled iteration budget from the study's
  // towed state (the long SP run, or with --only-full 1 the full one; errors against its end).
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "sp_iterations,n,J,thrust,rt_sp,balance,one_minus_t,one_minus_wt,dhp_w,dhp_error\n";
  }
  fmt::print("\n{:>6} {:>8} {:>7} {:>8} {:>8} {:>9} {:>7} {:>7} {:>8} {:>8}\n", "SP its", "n", "J",
             "T [N]", "R_SP [N]", "balance", "1-t", "1-wT", "DHP [W]", "DHP err");
  const sp::SelfPropulsionResult& long_run = only_full ? r_full : r_ref;
  for (const sp::UpdateRecord& u : long_run.history) {
    const Factors f = factors_of(prop, long_run, u);
    const double err = f.dhp / long_run.factors.dhp_w - 1.0;
    fmt::print("{:6d} {:8.5f} {:7.4f} {:8.5f} {:8.5f} {:+9.2e} {:7.4f} {:7.4f} {:8.5f} {:+7.2f}%\n",
               u.flow_iterations, u.n, u.j, u.thrust, u.rt_sp, u.residual / u.thrust, f.one_minus_t,
               f.one_minus_wt, f.dhp, 100.0 * err);
    if (out) {
      out << fmt::format("{},{:.8g},{:.8g},{:.8g},{:.8g},{:.6g},{:.8g},{:.8g},{:.8g},{:.6g}\n",
                         u.flow_iterations, u.n, u.j, u.thrust, u.rt_sp, u.residual / u.thrust,
                         f.one_minus_t, f.one_minus_wt, f.dhp, err);
    }
  }
  return 0;
}
