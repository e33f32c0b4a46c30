// Self-propulsion results as JSON and the disk-plane fields as CSV and VTK (docs/selfprop.md).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

#include "hullopt/selfprop/self_propulsion.hpp"

namespace hullopt::selfprop {

[[nodiscard]] nlohmann::json to_json(const SelfPropulsionResult& result);

/// One row per disk cell: position, r, θ, nominal/total/induced/effective axial velocity (/U0),
/// swirl velocity, axial body force [N/m³], overlap volume.
void write_disk_csv(const std::filesystem::path& file, const SelfPropulsionResult& result);

/// The same fields as a VTK legacy POLYDATA point set (one vertex per disk cell).
void write_disk_vtk(const std::filesystem::path& file, const SelfPropulsionResult& result);

}  // namespace hullopt::selfprop
