// Export of a study: every evaluation and the final Pareto set as CSV, and an SVG plot of a
// two-objective front with the dominated points coloured by generation.
#pragma once

#include <string>
#include <vector>

#include "hullopt/optimizer/study_db.hpp"

namespace hullopt::opt {

// Columns: id, generation, status, x0..x{n-1}, f0.., g0.., h0.., cv, wall_s, worker, started,
// finished, attempts, error, artifact. Throws std::runtime_error naming the file on I/O failure.
void write_evaluations_csv(const std::vector<StoredEvaluation>& evs, const std::string& path);

// The feasible non-dominated evaluations (ok, violation 0 with the equality tolerance).
std::vector<StoredEvaluation> pareto_set(const std::vector<StoredEvaluation>& evs);

// Same columns as write_evaluations_csv, for the Pareto set only.
void write_pareto_csv(const std::vector<StoredEvaluation>& evs, const std::string& path);

// Needs two objectives. Points: each ok evaluation, shaded from light (early generations) to dark;
// infeasible ones as crosses; the Pareto set as red dots joined by a line.
void write_front_svg(const std::vector<StoredEvaluation>& evs, const std::string& path,
                     const std::string& title);

}  // namespace hullopt::opt
