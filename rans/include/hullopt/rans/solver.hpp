#pragma once
// Steady incompressible RANS on one structured block (docs/rans.md).
//
// Non-dimensional: lengths on L = grid.lpp, velocities on U0, p on rho U0^2 (p = 0 in the free
// stream), nu = 1/Rn. Free stream U0 along +x. Cell-centred finite volumes on general curvilinear
// hexahedra, SIMPLE/SIMPLEC with Rhie-Chow interpolation, bounded second-order upwind convection by
// deferred correction, multigrid-preconditioned CG for the pressure correction.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hullopt/grid/structured_grid.hpp"

namespace hullopt::rans {

enum class TurbulenceModel { Laminar, BaldwinLomax, KOmegaSST };
enum class Coupling { Simple, Simplec };

/// Thrown by run() when the solution blows up (NaN, |u| far beyond the free stream, residual
/// growth); the message names the iteration and the cell (i, j, k) and its position.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(const std::string& what, int iteration, std::array<int, 3> cell)
      : std::runtime_error(what), iteration_(iteration), cell_(cell) {}
  [[nodiscard]] int iteration() const { return iteration_; }
  [[nodiscard]] std::array<int, 3> cell() const { return cell_; }

 private:
  int iteration_;
  std::array<int, 3> cell_;
};

/// Bad settings or a grid the solver cannot use.
class SetupError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// When the automatic pressure relaxation gives up on 1: from iteration `start` on, the smallest
/// normalised continuity residual of the last `window` iterations is still above `level` and above
/// `progress` times the smallest one before that window (high and not falling). Measured at
/// relaxation 1 (docs/rans.md): the V parent's fine grid 3.7e-2 over iterations 101-150 (a
/// growing oscillation off the bow pole), its medium grid 6.7e-5.
struct StallRule {
  int start = 150;
  int window = 50;
  double level = 0.01;
  double progress = 0.5;
};

struct Settings {
  double reynolds = 1e6;  ///< Rn = U0 L / nu
  TurbulenceModel model = TurbulenceModel::BaldwinLomax;
  int max_iterations = 2000;
  double residual_drop = 1e-4;  ///< stop when every normalised residual is below this ...
  double force_tolerance =
      1e-3;  ///< ... and C_T varies less than this (relative) over the last 10 %
  int min_iterations = 50;
  int threads = 0;  ///< 0 = all OpenMP threads

  // Numerics (defaults suit ship grids; docs/rans.md).
  Coupling coupling = Coupling::Simplec;
  double velocity_relaxation = 0.8;
  /// Set: used as given for the whole run (SIMPLEC: 1; SIMPLE: about 1 - velocity_relaxation).
  /// Unset (automatic): 1, dropped once to stall_pressure_relaxation when the continuity residual
  /// stalls (continuity_stalled with pressure_stall; docs/rans.md, "The fine O-O grid").
  std::optional<double> pressure_relaxation;
  double stall_pressure_relaxation = 0.5;
  /// Automatic relaxation only: a run() that diverges starts again from where that call began,
  /// at half the pressure relaxation it diverged with (1 -> 0.5 -> 0.25), as long as that stays
  /// at or above this; below it the DivergenceError reaches the caller. In (0, 1]; 1: never.
  double min_pressure_relaxation = 0.25;
  bool bounded_convection = true;  ///< clip the linear-upwind face value between the two cells
  double convection_blend = 1.0;   ///< 0 = first-order upwind … 1 = (bounded) linear upwind
  /// Symmetry faces' tangential momentum term implicit per component instead of a lagged value:
  /// the same discrete equations at convergence, but lines next to a symmetry plane with a strong
  /// normal coupling (the Wigley wake sheet) no longer converge at ~3 % per 100 iterations.
  /// Unset: on for k-omega SST (same answer in fewer iterations), off for Baldwin-Lomax and
  /// laminar (BL's other iteration path ends in a C_F 4e-4 different; docs/rans.md, "Symmetry
  /// faces implicit").
  std::optional<bool> implicit_symmetry;
  int momentum_sweeps = 2;  ///< symmetric line Gauss-Seidel sweeps per momentum solve
  double pressure_tolerance =
      0.05;  ///< relative residual drop of the pressure correction per iteration
  int pressure_max_iterations = 30;
  double eddy_viscosity_relaxation = 0.5;  ///< SST's nu_t between iterations
  /// Baldwin-Lomax's nu_t between iterations: the outer layer hangs on F_max, whose first-peak
  /// choice in the separated stern flow is steep in the flow; 0.5 kept hull grids oscillating at
  /// residuals ~4e-4 even with the soft rule below, 0.2 converges them (docs/rans.md).
  double bl_relaxation = 0.2;
  /// Hold nu_t fixed from this iteration on (0 = update every iteration). Hull grids converge
  /// without it since Baldwin-Lomax's first-peak rule is soft (bl_peak_band, bl_relaxation); the
  /// analytic Wigley grid's sheet still needs it.
  int eddy_viscosity_freeze = 0;

  // Baldwin-Lomax (physics.md §5; AIAA 78-257). C_wk: the published 0.25 (CFL3D uses 1.0).
  double bl_cwk = 0.25;
  double bl_search_fraction =
      0.5;  ///< F_max is searched up to this fraction of each line's length ...
  double bl_max_distance = 0.2;  ///< ... and at most this far from the wall (on L)
  double bl_peak_drop =
      0.9;  ///< first-maximum rule: stop at the first peak F falls below this fraction of
  /// ... applied softly: a dip to r F_peak stops the search with weight 1 - smoothstep over
  /// bl_peak_drop ± bl_peak_band (0 = the hard rule), so nu_t is continuous in the flow.
  double bl_peak_band = 0.05;
  /// ... and, if > 0, only a peak that carries a fair part of the line's largest F over the search
  /// range may end it: weight times smoothstep of F_peak / F_top over [2/3, 4/3] of this. Keeps
  /// the stern lines by the propeller disk off near-wall humps (F ~ 0.1 F_top, dip ~ 0.9) that
  /// chose between a 7x different nu_t from design to design, but the towed wake along T stays
  /// as rough and the iterations double, so off by default (docs/rans.md, "BL wake along T").
  double bl_peak_fraction = 0.0;

  // k-omega SST (Menter 2003 form; docs/rans.md). Free stream on Inflow (and far-field inflow)
  // faces and as the initial field: k = 1.5 (Tu U0)^2, omega = k / (ratio nu).
  double sst_freestream_intensity = 0.01;        ///< Tu
  double sst_freestream_viscosity_ratio = 10.0;  ///< nu_t / nu
  double sst_relaxation = 0.8;                   ///< implicit under-relaxation of k and omega

  /// The automatic pressure relaxation's stall rule (unused when pressure_relaxation is set).
  StallRule pressure_stall;

  /// Velocity on Inflow faces (and far-field inflow) at a non-dimensional position; empty: (1, 0,
  /// 0).
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> inflow_velocity;
};

/// Force coefficients on the Wall faces, C = F / (0.5 rho U0^2 S0), S0 = wall area.
struct Forces {
  double ct = 0.0, cf = 0.0, cp = 0.0;  ///< x components: total, friction, pressure
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  Eigen::Vector3d friction = Eigen::Vector3d::Zero();
  Eigen::Vector3d pressure = Eigen::Vector3d::Zero();
  double s0 = 0.0;  ///< wall area [m^2]
};

/// Forces in newtons at model scale: F = C * 0.5 rho U0^2 S0.
struct ForcesNewton {
  Eigen::Vector3d total, friction, pressure;
};
ForcesNewton to_newtons(const Forces& f, double rho, double u0);

struct IterationRecord {
  int iteration = 0;
  double mass = 0.0;                 ///< normalised continuity residual
  std::array<double, 3> momentum{};  ///< normalised momentum residuals
  double ct = 0.0, cf = 0.0, cp = 0.0;
  int pressure_iterations = 0;
  std::array<double, 2> turbulence{};  ///< SST: normalised k and omega residuals (else 0)
  double pressure_relaxation = 0.0;    ///< the relaxation this iteration used
};

/// The stall rule on a residual history (a pure function; Settings::pressure_relaxation).
[[nodiscard]] bool continuity_stalled(std::span<const IterationRecord> history,
                                      const StallRule& rule);

struct RunReport {
  int iterations = 0;        ///< done in this call
  int total_iterations = 0;  ///< since the start of the state
  bool converged = false;
  /// The automatic pressure relaxation dropped at the end of this iteration (0: not, or not in
  /// this call); Solver::pressure_relaxation_drop() gives it for the whole state.
  int pressure_relaxation_drop = 0;
  /// Times this call started again at half the pressure relaxation after a divergence
  /// (automatic relaxation, Settings::min_pressure_relaxation); iterations and history are
  /// those of the last start.
  int divergence_restarts = 0;
  std::vector<IterationRecord> history;  ///< this call's iterations
};

/// Everything the next iteration depends on: restart from it gives the continuous run's results.
struct State {
  std::vector<Eigen::Vector3d> velocity;
  std::vector<double> pressure, eddy_viscosity;
  std::vector<double> turbulent_kinetic_energy, specific_dissipation;  ///< SST only (else empty)
  std::array<std::vector<double>, 3> face_flux;
  std::array<double, 4> residual_scale{};
  std::array<double, 2> turbulence_scale{};
  int iterations = 0;
  std::vector<IterationRecord> history;  ///< all iterations so far (for the stop criterion)
  /// The pressure relaxation in use (information) and the iteration after which the automatic one
  /// dropped (0: none). A solver with the automatic relaxation continues from the drop: 1 before,
  /// stall_pressure_relaxation after; one with a set relaxation keeps it.
  double pressure_relaxation = 0.0;
  int pressure_relaxation_drop = 0;
  /// The automatic relaxation's ceiling after divergence restarts (0: none) and their number.
  double pressure_relaxation_cap = 0.0;
  int divergence_restarts = 0;
};

/// Nominal wake on a polar grid over a disk normal to x: radius rp, hub radius rh, centre (y, z).
struct WakeSpec {
  double x = 0.0;  ///< plane position [m], ship frame
  double y = 0.0, z = 0.0;
  double radius = 0.0, hub_radius = 0.0;
  int radial = 10, angular = 36;
};
struct WakeSample {
  double r = 0.0, theta = 0.0;         ///< [m], [rad] (theta from +z towards +y)
  Eigen::Vector3d position, velocity;  ///< position [m]; velocity u/U0
};
struct WakeField {
  std::vector<WakeSample> samples;
  double mean_axial = 0.0;  ///< 1 - w_n: area-weighted mean u/U0 over the disk, hub excluded
};

/// Baldwin-Lomax's outer-layer scales on one wall line as the model evaluates them on the current
/// flow (a diagnostic; lengths on L, nu_t on nu). Candidates are the peaks of F(y) that may end the
/// F_max search (docs/rans.md); y_max, F_max and F_wake are their weighted means.
struct BaldwinLomaxLine {
  std::array<int, 3> wall_cell{};  ///< (i, j, k) of the line's cell on the wall
  int direction = 0;               ///< grid direction of the line
  bool wake = false;               ///< a symmetry-face wake line
  Eigen::Vector3d wall_point = Eigen::Vector3d::Zero();  ///< wall face centre / L
  double yplus1 = 0.0;                                   ///< y+ of the wall cell centre
  int candidates = 0;
  int peak_index = -1;  ///< cell index along the line of the heaviest candidate's peak
  double peak_weight = 0.0;
  double y_max = 0.0, f_max = 0.0, f_wake = 0.0;
  double y_kleb = 0.0;       ///< y_max / C_Kleb: beyond it Klebanoff cuts the outer nu_t
  int crossover_index = -1;  ///< first cell where the outer nu_t is taken (inner >= outer)
  double y_crossover = 0.0, nut_crossover = 0.0;
  double nut_max = 0.0;      ///< largest nu_t / nu on the line
  std::vector<double> y, f;  ///< F(y) = y |Omega| (1 - exp(-y+/A+)) over the searched cells
};

struct WallStatistics {
  double yplus_mean = 0.0, yplus_max = 0.0;
  std::size_t wall_faces = 0;
};

class Solver {
 public:
  Solver(const grid::StructuredGrid& grid, Settings settings);
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  [[nodiscard]] std::size_t cell_count() const;
  [[nodiscard]] std::array<int, 3> cell_dims() const;
  [[nodiscard]] std::span<const Eigen::Vector3d> cell_centres() const;     ///< ship frame [m]
  [[nodiscard]] std::span<const double> cell_volumes() const;              ///< [m^3]
  [[nodiscard]] std::span<const Eigen::Vector3d> cell_velocities() const;  ///< u/U0
  [[nodiscard]] std::span<const double> cell_pressures() const;            ///< p/(rho U0^2)
  [[nodiscard]] std::span<const double> eddy_viscosity() const;  ///< nu_t on U0 L (x Rn: nu_t/nu)
  [[nodiscard]] const Settings& settings() const;
  /// The pressure relaxation the next iteration uses, and the iteration after which the automatic
  /// one dropped to Settings::stall_pressure_relaxation (0: it did not; always 0 when set).
  [[nodiscard]] double pressure_relaxation() const;
  [[nodiscard]] int pressure_relaxation_drop() const;
  /// Restarts at half the pressure relaxation after a divergence since the start of the state.
  [[nodiscard]] int divergence_restarts() const;
  /// SST only (empty otherwise): k/U0^2, omega L/U0, wall distance of the cell centres / L.
  [[nodiscard]] std::span<const double> turbulent_kinetic_energy() const;
  [[nodiscard]] std::span<const double> specific_dissipation() const;
  [[nodiscard]] std::span<const double> wall_distance() const;

  /// Per cell, f* = f Lpp / (rho U0^2); empty = none. Throws SetupError on a wrong size or NaN.
  void set_body_force(std::vector<Eigen::Vector3d> f);

  /// Iterate from the current state until converged or max_iterations more iterations.
  RunReport run(int max_iterations);

  [[nodiscard]] Forces forces() const;
  [[nodiscard]] WallStatistics wall_statistics() const;
  [[nodiscard]] WakeField nominal_wake(const WakeSpec& spec) const;
  /// Velocity (u/U0) at a point [m], from the nearest cell and its gradient.
  [[nodiscard]] Eigen::Vector3d velocity_at(const Eigen::Vector3d& x) const;
  /// Baldwin-Lomax on the current flow, per wall line (any model; nothing is changed).
  [[nodiscard]] std::vector<BaldwinLomaxLine> baldwin_lomax_lines() const;

  [[nodiscard]] State state() const;
  void set_state(State s);

  /// VTK XML structured grid: velocity, pressure, cp, eddy viscosity, y+, wall shear, surface cp.
  void write_vtk(const std::filesystem::path& file) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hullopt::rans
