// One evaluation of a design, stage by stage: modify → hydrostatics and geometric constraints →
// grid (quality gate) → towed RANS → self-propulsion → zigzag → correlation → objectives. Each
// stage is a function with plain values in and out; a failing stage throws StageFailure, which
// the pipeline records with its reason. Stages whose module is not in this build are named seams
// that fail with "stage X not available in this build" — never made-up numbers.
#pragma once

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hullopt/nurbs/hull.hpp"
#include "hullopt/study/config.hpp"
#include "hullopt/study/correlation.hpp"
#include "hullopt/study/quantities.hpp"
#include "hullopt/zigzag/manoeuvre.hpp"

namespace hullopt::study {

struct StageFailure : std::runtime_error {
  StageFailure(std::string stage_name, const std::string& reason)
      : std::runtime_error("stage " + stage_name + ": " + reason), stage(std::move(stage_name)) {}
  std::string stage;
};

// The design variables' values (dCp and dLp as in Table III, in [-1, 1]).
struct DesignPoint {
  double t = 0.0, dcp = 0.0, dlp = 0.0;
};
DesignPoint design_from_vector(const StudyConfig& c, std::span<const double> x);
std::vector<double> vector_from_design(const StudyConfig& c, const DesignPoint& d);

struct Parents {
  std::vector<nurbs::HullSurface> hulls;
  std::vector<nurbs::Hydrostatics> hydrostatics;
  std::vector<std::string> names;
  int reference = 0;
  const nurbs::Hydrostatics& reference_hydrostatics() const {
    return hydrostatics[static_cast<std::size_t>(reference)];
  }
};
// Imports the parents and checks that two of them can be blended. Throws StudyError.
Parents load_parents(const StudyConfig& c);
// The parents as design points (T = 0 and T = 1, no Cp-curve change).
std::vector<DesignPoint> parent_designs(const StudyConfig& c);

// ---- the stages ---------------------------------------------------------------------------
// Which stages the study's objectives and constraints need (hydrostatics always).
std::vector<Stage> needed_stages(const StudyConfig& c);
// Whether this build can run a stage, and if not, why.
std::optional<std::string> stage_unavailable(const std::string& stage);

// Blend (Eq. 11) then Lackenby shift (Eq. 12–14), nurbs::modify. Throws StageFailure("modify").
nurbs::HullSurface modify_stage(const Parents& parents, const DesignSpace& space,
                                const DesignPoint& d);
// The same, with the hull's hydrostatics and the geometric constraint values (nurbs::
// evaluate_design): section_order (> 0: sections keep their order) and main_dimensions (>= 0:
// Lpp, B, D kept). A design whose sections would cross has no hull and says why in `rejected`.
struct ModifiedDesign {
  nurbs::HullSurface hull;
  nurbs::Hydrostatics hydrostatics;
  Quantities q;
  std::string rejected;
};
ModifiedDesign modify_and_measure(const Parents& parents, const DesignSpace& space,
                                  const DesignPoint& d);
Quantities hydrostatic_quantities(const nurbs::Hydrostatics& h,
                                  const nurbs::Hydrostatics& reference);

struct CfdState;  // the design's grid and flow solver, from the towed stage to self-propulsion
struct TowedResult {
  Quantities q;
  nlohmann::json report;                         // forces, convergence history
  std::map<std::string, nlohmann::json> fields;  // "surface" (C_p), "wake" (nominal wake)
  std::shared_ptr<CfdState> cfd;
};
struct SelfPropResult {
  Quantities q;
  nlohmann::json report;
};
struct ZigzagOutput {
  Quantities q;
  zigzag::ZigzagResult result;
  std::vector<std::string> notes;
};
// grid + towed RANS (the grid's quality gate is part of this stage's first half).
// The polar caps' layout of a study's grids (grid::CapLayout, kept here without gridgen's
// headers because the grid stage is optional): cells along i and lengths (Lpp) of the two caps.
struct StudyCapLayout {
  int bow_cells = 0, stern_cells = 0;
  double bow_length = 0.0, stern_length = 0.0;
};
// cap_layout: the layout to grid with; unset, the grid generator's own choice for this hull.
TowedResult towed_stage(const StudyConfig& c, const nurbs::HullSurface& hull,
                        const nurbs::Hydrostatics& h, const std::filesystem::path& folder,
                        const std::atomic<bool>* cancel = nullptr,
                        std::optional<StudyCapLayout> cap_layout = std::nullopt);
// The reference parent's cap layout on the study's grid: every design of a study is gridded with
// it, so the grids share one topology and change continuously with the design (docs/grid.md).
// Unset when the build has no CFD or the reference does not grid.
std::optional<StudyCapLayout> study_cap_layout(const StudyConfig& c, const Parents& parents);
SelfPropResult selfprop_stage(const StudyConfig& c, const nurbs::HullSurface& hull,
                              const nurbs::Hydrostatics& h, const TowedResult& towed,
                              const std::filesystem::path& folder);
ZigzagOutput zigzag_stage(const StudyConfig& c, const nurbs::Hydrostatics& h,
                          const SelfPropResult* sp);

// Constraint values in the optimizer's convention (feasible when <= 0), one per constraint:
// (min − q)/|min| or (q − max)/|max| (divided by 1 when the bound is 0); both bounds: the larger.
double constraint_value(const ConstraintSpec& k, double q);

struct EvaluationResult {
  std::string status = "ok";  // ok | infeasible (stopped at the geometric gate) | failed
  std::string failed_stage, reason;
  Quantities computed;   // as the stages produced them
  Quantities corrected;  // through the correlation curves
  std::vector<double> objectives, constraints;
  std::map<std::string, double> stage_seconds;
  nlohmann::json to_json() const;
};

class Pipeline {
 public:
  Pipeline(StudyConfig c, Parents p);
  // Runs one design and writes its artifacts into folder (created; cleared first). Never throws
  // for a failing stage: the result says which stage failed and why. result.json is written last,
  // so a folder without it is an unfinished evaluation.
  EvaluationResult evaluate(const DesignPoint& d, const std::filesystem::path& folder,
                            const std::atomic<bool>* cancel = nullptr) const;
  const StudyConfig& config() const { return c_; }
  const Parents& parents() const { return p_; }

 private:
  StudyConfig c_;
  Parents p_;
  Correlations corr_;
  std::vector<Stage> stages_;
  std::optional<StudyCapLayout> cap_layout_;  // the reference parent's, for every design
};

// Writes text to file through a temporary and a rename (complete or absent).
void write_file_atomic(const std::filesystem::path& file, const std::string& text);
// Writes the hull as IGES in the ship frame, with hullopt's frame record.
void write_hull_iges(const nurbs::HullSurface& hull, const std::filesystem::path& file);

}  // namespace hullopt::study
