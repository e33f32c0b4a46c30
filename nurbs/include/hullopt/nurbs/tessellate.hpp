// Triangle meshes of trimmed patches.
#pragma once

#include <array>
#include <vector>

#include "hullopt/nurbs/trim.hpp"

namespace hullopt::nurbs {

struct Mesh {
  std::vector<Point3> vertices;
  std::vector<Point3> normals;             // unit surface normals (su x sv), one per vertex
  std::vector<Point2> uv;                  // parameters of each vertex on its patch
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_patch;         // patch index of every triangle
};

// Tessellation on a parameter grid fine enough that the chord error stays below
// `chordal_tolerance` (model units, estimated from second derivatives per knot span); triangles
// whose centroid is outside the trim are dropped. Appends to `mesh`.
void tessellate(const Patch& patch, double chordal_tolerance, Mesh& mesh, int patch_index = 0);

}  // namespace hullopt::nurbs
