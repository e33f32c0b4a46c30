// The study file (TOML, docs/study.md): everything that defines a design study. Every key has a
// default; an unknown key, a wrong type or an impossible value is a StudyError naming the key, the
// file and the line.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hullopt::study {

struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ParentSpec {
  std::string name;            // label in reports; default: the file stem
  std::filesystem::path file;  // IGES file, absolute (resolved against the study file's folder)
  std::string unit = "file";   // file | m | mm | cm | in | ft
  std::string axes = "auto";   // signed file axes that become ship x, y, z, or auto
  std::string body = "auto";   // auto | half | full
  std::optional<double> draft, waterline, lpp, ap;
};

// One design variable: free within [lower, upper], or fixed (lower == upper, not optimized).
struct Variable {
  std::string name;  // T, dCp, dLp
  double lower = 0.0, upper = 0.0;
  bool free() const { return upper > lower; }
};

struct DesignSpace {
  Variable t{"T", 0.0, 1.0};       // blending, Eq. 11: 0 = first parent, 1 = second parent
  Variable dcp{"dCp", -1.0, 1.0};  // Cp-curve control, Eq. 12: ΔCp = dCp · ΔCp_max
  Variable dlp{"dLp", -1.0, 1.0};  // ΔLp = dLp · ΔLp_max
  double dcp_max = 0.01;
  double dlp_max = 0.02;
  std::string body = "aft";          // half-body whose sections are shifted: aft | fore
  bool allow_extrapolation = false;  // T outside [0, 1]
};

// Model-scale condition (Fn = 0, double body). U = Rn ν / Lpp.
struct Condition {
  double reynolds = 3.11e6;
  double lpp = 0.0;       // model Lpp (m); 0: the parents' Lpp
  double rho = 1000.0;    // kg/m³
  double nu = 1.0e-6;     // kinematic viscosity (m²/s)
  double scale = 1.0;     // ship length / model length, for the skin-friction correction
  double delta_cf = 0.0;  // roughness allowance ΔC_F
};

struct PropellerSpec {
  std::string model = "wageningen-b";  // open-water model: wageningen-b | table
  std::filesystem::path table;         // CSV J, KT, KQ when model = "table"
  double diameter = 0.0;               // m (model scale); 0: KP458 proportion 9.86/320 Lpp
  double pitch_ratio = 0.72;           // P/D at 0.7 R
  double area_ratio = 0.431;           // A_E/A_0
  int blades = 4;
  double hub_ratio = 0.167;  // hub diameter / D
  double x = 0.98;           // disk centre, x / Lpp from the FP
  double z = 0.0;            // disk centre below the waterline (m); 0: -0.6 draft
};

struct GridSpec {
  std::string level = "medium";  // coarse | medium | fine
  int ni = 0, nj = 0, nk = 0;    // overrides of the level's point counts (0: the level's)
  double y_plus = 1.0;           // first-cell y+ target
  double far_field = 2.0;        // outer boundary distance in Lpp
  double min_quality = 0.0;  // gate: every cell's scaled corner Jacobian must exceed this (-1..1)
};

struct RansSpec {
  std::string turbulence = "baldwin-lomax";  // laminar | baldwin-lomax | k-omega-sst
  int max_iterations = 2000;
  double residual_drop = 1e-4;
  double force_tolerance = 1e-3;
  int threads = 0;  // per evaluation; 0: all cores / workers
  // The solver's defaults: unset pressure relaxation is automatic (1, dropped once to 0.5 when
  // the continuity residual stalls, as on the fine grid; docs/rans.md); the eddy viscosity is
  // never frozen. A freeze makes the self-propelled answer depend on when it strikes
  // (docs/selfprop.md), so it is off unless asked for.
  std::optional<double> pressure_relaxation;  // unset: automatic
  int freeze_eddy_viscosity = 0;              // 0: never freeze
};

struct SelfPropSpec {
  int max_iterations = 40;         // propeller-rate updates before giving up (2000 iterations)
  double thrust_tolerance = 2e-3;  // |T − (R_T(SP) − SFC)| <= tol · T
  int rans_iterations = 50;        // RANS iterations between propeller-rate updates
  double flow_tolerance = 1e-3;    // R_T(SP), K_T, K_Q settled within this over flow_window
  int flow_window = 150;           // RANS iterations over which the flow must have settled
  std::string propeller_model = "prescribed";    // prescribed | interactive (docs/selfprop.md)
  std::string propeller_induction = "momentum";  // interactive model: momentum | vortex
  double load_relaxation = 1.0;  // propeller load under-relaxation ω in (0, 1] (docs/selfprop.md)
};

struct ManoeuvringSpec {
  std::string test = "10/10";             // zigzag δ/ψ
  int first_side = 1;                     // +1 rudder first to starboard, -1 to port
  std::string reference_ship = "kvlcc2";  // built-in ship or TOML ship file for borrowed data
  std::string wake = "auto";              // auto | selfprop | model: where w_P0, t_P come from
};

// A bound on a named quantity: min <= q <= max (either may be absent).
struct ConstraintSpec {
  std::string quantity;
  std::optional<double> min, max;
};

// CFD–EFD correlation of one quantity (paper §3.3): pairs (computed, measured) on reference hulls.
struct CorrelationSpec {
  std::string quantity;
  std::vector<double> computed, measured;
  std::string form = "linear";  // linear: measured = a computed + b; proportional: b = 0
};

struct OptimizerSpec {
  std::string algorithm = "moga";  // moga | nsga2 | sqp
  int pop = 10;
  int generations = 10;  // including the initial population
  unsigned long long seed = 1;
  double crossover_rate = 1.0;  // moga default (paper); nsga2 default 0.9
  double mutation_rate = 0.02;  // moga default (paper); nsga2: per variable, < 0 = 1/N
  bool elitist = true;          // moga
  std::string objective;        // sqp: which objective (default: the first)
  std::vector<double> x0;       // sqp start (free variables); empty: centre of the bounds
  double fd_step = 1e-3;        // sqp relative finite-difference step
  std::string fd_scheme = "central";
  double xtol_abs = 0.0;       // sqp: stop when a step moves every variable by less (0: off)
  long max_evaluations = 200;  // sqp
  int workers = 1;
  bool mpi = false;
  double timeout_s = 0.0;                 // per evaluation; 0: none
  std::string on_failure = "infeasible";  // infeasible | retry | stop
  bool evaluate_parents = true;           // evaluate the parents first (marked in the report)
  // A design that breaks a geometric constraint stops after the hydrostatics (cheap) and is
  // handed to the optimizer as a failure; off (the default for sqp, which needs values on both
  // sides of a bound) it runs the whole pipeline.
  bool gate_infeasible = true;
};

struct StudyConfig {
  std::filesystem::path file;  // the study file, absolute
  std::string name;
  std::filesystem::path output;     // absolute
  std::vector<ParentSpec> parents;  // 1 or 2
  int reference_parent = 0;         // index into parents: tables in % of it, displacement ratio
  DesignSpace design;
  Condition condition;
  PropellerSpec propeller;
  GridSpec grid;
  RansSpec rans;
  SelfPropSpec selfprop;
  ManoeuvringSpec manoeuvring;
  std::vector<std::string> objectives{"DHP", "OSA"};
  std::vector<ConstraintSpec> constraints;
  std::vector<CorrelationSpec> correlations;
  OptimizerSpec optimizer;

  // The free variables, in the order of the optimizer's design vector.
  std::vector<Variable> free_variables() const;
};

// Reads and checks a study file. Relative paths are taken from the file's folder.
StudyConfig load_study(const std::filesystem::path& file);
StudyConfig parse_study(const std::string& text, const std::filesystem::path& file);

// The part of the configuration that decides results (everything but workers, MPI, timeout),
// as canonical JSON text; stored in the study database so a resume is the same study.
std::string result_defining_json(const StudyConfig& c);

}  // namespace hullopt::study
