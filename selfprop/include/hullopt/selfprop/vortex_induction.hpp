// Panel-to-panel induction of the infinitely-bladed propeller by Biot–Savart: bound vortices on
// the n_θ × n_r panel disk and free vortices in the wake (docs/selfprop.md, "Vortex induction").
//
// Time-averaged vortex system of one panel carrying the bound circulation Γ of each of Z blades
// (canonical frame: x downstream, the blade moving along φ̂ = x̂ × r̂). A blade that carries Γ
// only while it crosses the panel's sector leaves, per passage, a closed vortex: its bound
// segment, two helical trailing pieces (at the panel's inner and outer radius) and the radial
// starting and stopping vortices at the sector edges, all convected downstream. Averaged over
// the Z n passages per second this is exactly the sum of
//  - "horseshoes": the bound radial vortex spread over the sector (ZΓ/(2π) per radian) with
//    semi-infinite axial trailing lines at the two radii (swirl, and the bound term);
//  - "rings": closed sector-shaped rings in the planes x = const (arc at the outer radius,
//    radial edge, arc at the inner radius, radial edge), a stack of density γ = f Γ per unit x,
//    f = Z (ωr − V_t − u_t) / (2π r (V_a + u_a)): the tangential part of the helical trailing
//    vorticity and the starting/stopping vortices (the axial induction).
// f is the moderately-loaded wake: the helix pitch of each panel's free vortices is its
// hydrodynamic pitch angle at the lifting line, held constant down the wake (no contraction, no
// further acceleration of the slipstream, no swirl convection). The geometry alone fixes the
// influence coefficients; the advance enters only through f, a per-panel factor applied with the
// matrices (computed once per geometry).
#pragma once

#include <span>
#include <vector>

#include "hullopt/selfprop/blade_element.hpp"

namespace hullopt::selfprop {

/// How the interactive model takes the induced velocities of its free vortices: strip momentum
/// per panel (the default, no panel-to-panel induction) or the vortex system below.
enum class Induction { Momentum, Vortex };

/// Discretisation of the vortex system (lengths in units of the propeller radius R).
struct VortexWakeSettings {
  int sub_angles = 8;         ///< bound lines and arc chords per panel (even: none on a centre)
  double length = 200.0;      ///< wake length / R
  double first_step = 0.002;  ///< first ring spacing / R (rings at the midpoints)
  double growth = 1.05;       ///< ratio of successive ring spacings
};

/// Induced velocity at a panel centre: along the shaft and along the blade motion (ω̂ × r̂).
struct InducedVelocity {
  double axial = 0.0, tangential = 0.0;
};

class VortexInduction {
 public:
  VortexInduction(const PropellerGeometry& geometry, const PanelDisk& panels,
                  VortexWakeSettings wake = {});

  /// At panel p from panel q, per unit Γ of q: the horseshoe part (bound + axial trailing).
  [[nodiscard]] InducedVelocity horseshoe(std::size_t p, std::size_t q) const;
  /// At panel p from panel q, per unit f Γ of q [f in 1/m]: the ring stack.
  [[nodiscard]] InducedVelocity rings(std::size_t p, std::size_t q) const;

  /// u at every panel centre for circulations gamma and wake factors factor (one per panel).
  void induced(std::span<const double> gamma, std::span<const double> factor,
               std::span<double> axial, std::span<double> tangential) const;

  /// Induced velocity at any point, canonical coordinates: x downstream of the disk [m], radius
  /// [m], angle psi [rad] in the sense of rotation from the centre of panel column 0. Returns
  /// the axial and the blade-wise (rotation-sense) components.
  [[nodiscard]] InducedVelocity velocity_at(double x, double r, double psi,
                                            std::span<const double> gamma,
                                            std::span<const double> factor) const;

  /// The moderately-loaded wake factor f of a section [1/m].
  [[nodiscard]] double wake_factor(double r, SectionInflow inflow, double ua, double ut,
                                   double n) const;

  [[nodiscard]] const PanelDisk& panels() const { return panels_; }
  [[nodiscard]] int ring_count() const { return static_cast<int>(ring_x_.size()); }

 private:
  PropellerGeometry geometry_;
  PanelDisk panels_;
  VortexWakeSettings wake_;
  int sense_ = 1;  ///< +1: the blade moves toward increasing panel θ
  std::vector<double> ring_x_, ring_dx_;
  std::vector<double> edges_;  ///< radial panel edges [m]
  /// [d][i][j]: target radial panel i, source radial panel j, target d sectors ahead of the
  /// source in the sense of rotation.
  std::vector<InducedVelocity> hs_, ring_;
  [[nodiscard]] std::size_t slot(std::size_t p, std::size_t q) const;
};

/// Diagnostics of the vortex solve.
struct VortexSolveInfo {
  int iterations = 0;     ///< Newton iterations
  double residual = 0.0;  ///< max scaled residual at the end (|Γ − ½ c W C_L| / max |Γ|, ...)
};

/// Solves every panel of the disk with the induced velocities of all panels (Newton on the
/// circulations Γ and the ring densities σ = f Γ together, started from the strip-momentum
/// solution) and sums T, Q as solve_disk does. Throws PropellerError when it does not converge.
[[nodiscard]] DiskSolution solve_disk_vortex(const BladeElementModel& model,
                                             const VortexInduction& induction,
                                             std::span<const SectionInflow> inflow, double n,
                                             double rho, VortexSolveInfo* info = nullptr);

}  // namespace hullopt::selfprop
