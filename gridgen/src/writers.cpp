#include "hullopt/grid/writers.hpp"

#include <cstdio>
#include <fstream>
#include <string>

namespace hullopt::grid {

namespace {
std::ofstream open_out(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out)
    throw GridError(file.string() +
                    ": cannot open for writing; check the folder exists and is writable");
  out.precision(17);
  return out;
}
}  // namespace

void write_vts(const StructuredGrid& g, const std::filesystem::path& file) {
  validate_layout(g);
  auto out = open_out(file);
  const std::string extent = "0 " + std::to_string(g.ni - 1) + " 0 " + std::to_string(g.nj - 1) +
                             " 0 " + std::to_string(g.nk - 1);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n"
      << "<StructuredGrid WholeExtent=\"" << extent << "\">\n";
  // The boundary tags (grid::Boundary values, one per cell face and side) and Lpp travel as
  // FieldData, so that `hullopt rans` / `selfprop` read the grid back with its boundaries.
  out << "<FieldData>\n";
  for (int s = 0; s < 6; ++s) {
    const auto& tags = g.tags[static_cast<std::size_t>(s)];
    out << "<DataArray type=\"UInt8\" Name=\"boundary_" << to_string(static_cast<Side>(s))
        << "\" NumberOfTuples=\"" << tags.size() << "\" format=\"ascii\">\n";
    for (std::size_t n = 0; n < tags.size(); ++n)
      out << static_cast<int>(tags[n]) << ((n + 1) % 40 == 0 ? '\n' : ' ');
    out << "\n</DataArray>\n";
  }
  out << "<DataArray type=\"Float64\" Name=\"lpp\" NumberOfTuples=\"1\" format=\"ascii\">" << g.lpp
      << "</DataArray>\n</FieldData>\n";
  out << "<Piece Extent=\"" << extent << "\">\n"
      << "<CellData Scalars=\"k_layer\">\n<DataArray type=\"Int32\" Name=\"k_layer\" "
         "format=\"ascii\">\n";
  for (int k = 0; k + 1 < g.nk; ++k)
    for (int c = 0; c < (g.ni - 1) * (g.nj - 1); ++c) out << k << '\n';
  out << "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" "
         "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : g.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "</DataArray>\n</Points>\n</Piece>\n</StructuredGrid>\n</VTKFile>\n";
  if (!out) throw GridError(file.string() + ": write failed (disk full?)");
}

void write_plot3d(const StructuredGrid& g, const std::filesystem::path& file) {
  validate_layout(g);
  auto out = open_out(file);
  out << 1 << '\n' << g.ni << ' ' << g.nj << ' ' << g.nk << '\n';
  for (int c = 0; c < 3; ++c)
    for (const auto& p : g.points) out << p[c] << '\n';
  if (!out) throw GridError(file.string() + ": write failed (disk full?)");
}

StructuredGrid read_plot3d(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw GridError(file.string() + ": cannot open Plot3D file");
  int blocks = 0;
  StructuredGrid g;
  if (!(in >> blocks >> g.ni >> g.nj >> g.nk) || blocks != 1 || g.ni < 2 || g.nj < 2 || g.nk < 2)
    throw GridError(file.string() + ": not a single-block formatted Plot3D grid");
  g.points.resize(static_cast<std::size_t>(g.ni) * g.nj * g.nk);
  for (int c = 0; c < 3; ++c)
    for (auto& p : g.points)
      if (!(in >> p[c])) throw GridError(file.string() + ": Plot3D file ends early");
  for (int s = 0; s < 6; ++s) g.fill_tags(static_cast<Side>(s), Boundary::Interior);
  return g;
}

}  // namespace hullopt::grid
