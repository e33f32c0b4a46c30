// CAD-emulation hull-form modification (the paper's "System 2", physics.md §2): Lackenby-type
// section shifting (Eq. 12–14), the design variables of Table III, blend-then-shift in one call,
// and the geometric constraints H_i >= 0 of the design problem.
#pragma once

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "hullopt/nurbs/hull.hpp"

namespace hullopt::nurbs {

enum class HalfBody { aft, fore };

// A design that cannot be built (sections would cross, no parallel middle body to move, ...).
// The message names the design-variable values and what to change.
struct ModifyError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The sectional-area curve of one half body in the variables of physics.md §2.2: ξ from midship
// (0) to the perpendicular (1), y = A/A_M.
struct AreaCurve {
  HalfBody half = HalfBody::aft;
  double cp = 0.0;  // half-body prismatic coefficient ∫ y dξ (from the hull's hydrostatics)
  double lp = 0.0;  // parallel middle body end (half-body fraction)
  double end =
      1.0;  // ξ_e: sections from here outwards stay (the end profile); 1 = the perpendicular
  // ξ_m: sections up to here stay. 0 when midship is a patch edge; on a face that spans midship
  // (KCS's bottom plane and side), the outermost pole of the knot-span cells that reach into the
  // other half, so that the other half and the midship section keep every pole they depend on.
  double start = 0.0;
  double y_lp = 1.0;  // y at lp
  double midship_area = 0.0;
};

// Shift function δξ(ξ) = w(ξ) (ΔLp + β (ξ − Lp)) on [Lp, ξ_e] with w = (ξ_e − ξ)/(ξ_e − Lp), which
// is Eq. 12 of physics.md when ξ_e = 1; 0 beyond ξ_e and on the other half. β is solved so that ∫
// δξ dy over the parent's measured area curve is ΔCp. On the parallel middle body (a cylinder,
// where every monotone map gives the same shape) a cubic from δ = δ' = 0 at ξ_m (midship, or the
// end of the cells that reach across it) to Eq. 12's value ΔLp and slope at Lp, instead of the
// linear ΔLp ξ/Lp: the map stays C1 there, and 0 on [0, ξ_m].
struct ShiftPlan {
  AreaCurve curve;
  double dcp = 0.0;  // ΔCp (absolute)
  double dlp = 0.0;  // ΔLp (absolute, half-body fraction)
  double beta = 0.0;
  double slope_lp = 0.0;   // δ' at Lp (from Eq. 12's side)
  double min_slope = 1.0;  // min over ξ of d(ξ + δξ)/dξ: > 0 keeps the section order
  [[nodiscard]] double delta(double xi) const;  // δξ at ξ
};

struct ShiftOptions {
  // ξ_e; NaN: automatic, the forward end of the end profile (where the keel starts to rise aft,
  // or the forefoot forward), so the profile and the perpendicular's section stay put.
  double end = std::numeric_limits<double>::quiet_NaN();
  int stations = 12;  // Gauss stations of the area-curve integrals on [Lp, ξ_e]
};

// Cp, Lp and A_M of one half body, measured on the hull (its half-body integral, midship section
// and parallel-middle-body search only: cheaper than the full hydrostatics).
AreaCurve measure_area_curve(const HullSurface& hull, HalfBody half, double pmb_tolerance = 1e-3);

// Measures the area curve of one half body and solves the shift for (ΔCp, ΔLp) without applying
// it (no throw for crossing sections: min_slope tells). Throws ModifyError for a hull with no
// parallel middle body when ΔLp != 0.
ShiftPlan plan_shift(const HullSurface& hull, HalfBody half, double dcp, double dlp,
                     const ShiftOptions& options = {});
ShiftPlan plan_shift(const HullSurface& hull, const Hydrostatics& hydrostatics, HalfBody half,
                     double dcp, double dlp, const ShiftOptions& options = {});

// Moves the sections of one half body in x only: every control point's x goes to x + δx(x)
// (weights, y, z, knots and trims untouched), so the other half, the perpendiculars, Lpp, B, D
// and the profile stay. dcp = dlp = 0 returns the hull unchanged. Throws ModifyError (naming
// ΔCp and ΔLp) when the sections would cross.
HullSurface shift_sections(const HullSurface& hull, HalfBody half, double dcp, double dlp,
                           const ShiftOptions& options = {});
HullSurface apply_shift(const HullSurface& hull, const ShiftPlan& plan);

// Table III design variables.
struct Design {
  double t = 0.0;    // blend parameter T in [0, 1] (0: parent A; ignored with one parent)
  double dcp = 0.0;  // in [-1, 1]: ΔCp = dcp ΔCp_max
  double dlp = 0.0;  // in [-1, 1]: ΔLp = dlp ΔLp_max
};

struct DesignLimits {
  double dcp_max = 0.01;  // physics.md §2.2 defaults
  double dlp_max = 0.02;
  HalfBody half = HalfBody::aft;
  bool allow_extrapolation = false;  // T or dcp/dlp outside their boxes
  ShiftOptions shift;
};

// Parent B may be absent: then modify is shift only and T must be 0.
struct Parents {
  const HullSurface* a = nullptr;
  const HullSurface* b = nullptr;
};

// Blend (Eq. 11) then shift (Eq. 12–14). Throws BlendError / ModifyError with the design values.
HullSurface modify(const Parents& parents, const Design& design, const DesignLimits& limits = {});

// Geometric constraints, each H_i >= 0 when feasible (values, not flags).
struct GeometricConstraints {
  double displacement = 0.0;     // ∇/∇_ref − 0.998
  double main_dimensions = 0.0;  // tolerance − max relative change of Lpp, B, D (and draft)
  double section_order = 0.0;    // min d(ξ + δξ)/dξ of the shift (0 or less: sections cross)
  [[nodiscard]] bool feasible() const {
    return displacement >= 0 && main_dimensions >= 0 && section_order > 0;
  }
};

// Main dimensions of a hull, measured on the surface (D: highest point above the keel).
struct MainDimensions {
  double lpp = 0.0, beam = 0.0, draft = 0.0, depth = 0.0;
};
MainDimensions main_dimensions(const HullSurface& hull, const Hydrostatics& hydrostatics);

struct ConstraintSettings {
  double min_volume_ratio = 0.998;
  double dimension_tolerance = 1e-5;  // relative (the measured beam carries ~1e-7 of search noise)
};

GeometricConstraints geometric_constraints(const MainDimensions& reference_dims,
                                           double reference_volume, const MainDimensions& dims,
                                           double volume, double section_order,
                                           const ConstraintSettings& settings = {});

// One design end to end, as a study evaluates it: the hull (absent when the design was rejected,
// then `rejected` says why), its hydrostatics and its constraint values (section_order <= 0 for a
// rejected design, the others then 0). `reference`: the hull the constraints compare against
// (usually parent A).
struct DesignEvaluation {
  std::optional<HullSurface> hull;
  Hydrostatics hydrostatics;
  GeometricConstraints constraints;
  std::string rejected;
};
struct Reference {
  MainDimensions dims;
  double volume = 0.0;
};
Reference make_reference(const HullSurface& hull);
// The same from the hull's hydrostatics when they are at hand (a study computes the parents' once;
// make_reference(hull) computes them again, a third of a design evaluation's time).
Reference make_reference(const HullSurface& hull, const Hydrostatics& hydrostatics);
DesignEvaluation evaluate_design(const Parents& parents, const Design& design,
                                 const Reference& reference, const DesignLimits& limits = {},
                                 const ConstraintSettings& settings = {});

}  // namespace hullopt::nurbs
