// IGES import and export of trimmed NURBS patches. OpenCASCADE does the file work behind this
// header; no OCCT type appears here (DESIGN.md §5).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "hullopt/nurbs/trim.hpp"

namespace hullopt::iges {

// Every failure to read or write: one line naming the file, the problem and what to do.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Entities in the file's directory section, by IGES type number.
struct EntityCounts {
  int bspline_surface = 0;   // 128
  int bounded_surface = 0;   // 143
  int trimmed_surface = 0;   // 144
  int boundary = 0;          // 141
  int curve_on_surface = 0;  // 142
  int bspline_curve = 0;     // 126
  int other = 0;             // everything else (points, lines, colours, ...)
  int total = 0;
};

// What a file holds, in METRES and in the file's own axes (the ship-frame mapping is the hull
// layer's job). Patch k came from the k-th face in the order OCCT's translator produced them.
struct IgesModel {
  std::vector<nurbs::Patch> patches;
  // One per patch: the face was REVERSED (its normal is -(Su x Sv)); the geometry is kept as in
  // the file.
  std::vector<bool> reversed;
  double unit_to_metre = 1.0;  // file length unit in metres (0.001 for MM)
  std::string unit_name;       // as the global section spells it, e.g. "MM"
  EntityCounts entities;
  int faces = 0;               // faces produced by the translator (a face whose surface
                               // cannot be converted counts as a fail, not a patch)
  int trimmed_faces = 0;       // faces with trim loops: from 143/144, or a 128 face whose
                               // boundary is not its natural parameter rectangle
  int converted_surfaces = 0;  // faces whose surface was not a B-spline and was converted
  int warnings = 0;            // reader checks (load + transfer) at warning level
  int fails = 0;               // reader checks at failure level (the entity was skipped)
  // The start section's text (e.g. hullopt's ship-frame data): records joined, a record that
  // does not fill its 72 columns ends a line.
  std::string description;
};

// Reads every face of the file: its untrimmed B-spline surface and its trim loops as pcurves.
// Throws Error for a missing or unreadable file, a file that is not IGES, a truncated or corrupt
// file, or a file without any surface.
IgesModel read_iges(const std::filesystem::path& file);

enum class Unit { metre, millimetre, centimetre, inch, foot };

struct WriteOptions {
  Unit unit = Unit::metre;         // the file's length unit; coordinates are converted to it
  std::string author = "hullopt";  // global-section author field
  std::string description;         // start-section text (hullopt writes its frame data here)
};

// Writes each patch as an IGES 128 surface, or as 144 (128 + 142/126 trims) where the patch has
// loops. Patches are in metres. The file appears complete or not at all (temporary + rename).
// Throws Error for patches it cannot write (unclamped knots, inconsistent sizes) or I/O failures.
void write_iges(const std::filesystem::path& file, const std::vector<nurbs::Patch>& patches,
                const WriteOptions& options = {});

// Length of one unit in metres, and its IGES name ("M", "MM", ...).
double unit_in_metres(Unit unit);
const char* unit_name(Unit unit);

}  // namespace hullopt::iges
