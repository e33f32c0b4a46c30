#include "hullopt/rans/vts.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "vts_detail.hpp"

namespace hullopt::rans {

namespace {

using grid::GridError;

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = name + "=\"";
  std::size_t pos = 0;
  while ((pos = tag.find(key, pos)) != std::string::npos) {
    if (pos == 0 || tag[pos - 1] == ' ' || tag[pos - 1] == '\t' || tag[pos - 1] == '\n') {
      const std::size_t b = pos + key.size();
      const std::size_t e = tag.find('"', b);
      if (e == std::string::npos) return {};
      return tag.substr(b, e - b);
    }
    pos += key.size();
  }
  return {};
}

std::vector<unsigned char> base64_decode(const std::string& in) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  unsigned buf = 0;
  int bits = 0;
  for (char c : in) {
    const int v = val(c);
    if (v < 0) continue;
    buf = (buf << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buf >> bits) & 0xFFu));
    }
  }
  return out;
}

template <class T>
void append_raw(const unsigned char* p, std::size_t n, std::vector<double>& out) {
  for (std::size_t i = 0; i + sizeof(T) <= n; i += sizeof(T)) {
    T v;
    std::memcpy(&v, p + i, sizeof(T));
    out.push_back(static_cast<double>(v));
  }
}

// Values of one <DataArray ...>...</DataArray> element.
std::vector<double> read_array(const std::string& tag, const std::string& body,
                               const std::string& header_type, const std::string& file) {
  const std::string name = attribute(tag, "Name");
  const std::string format = attribute(tag, "format");
  const std::string type = attribute(tag, "type");
  std::vector<double> out;
  if (format.empty() || format == "ascii") {
    std::istringstream is(body);
    double v = 0.0;
    while (is >> v) out.push_back(v);
    return out;
  }
  if (format != "binary")
    throw GridError(file + ": DataArray \"" + name + "\" uses format=\"" + format +
                    "\"; only ascii and (uncompressed) binary are read — re-export the grid "
                    "without appended data");
  const auto raw = base64_decode(body);
  const std::size_t hs = header_type == "UInt64" ? 8 : 4;
  if (raw.size() < hs) throw GridError(file + ": DataArray \"" + name + "\" is empty or truncated");
  std::uint64_t nbytes = 0;
  if (hs == 8)
    std::memcpy(&nbytes, raw.data(), 8);
  else {
    std::uint32_t n32 = 0;
    std::memcpy(&n32, raw.data(), 4);
    nbytes = n32;
  }
  if (raw.size() < hs + nbytes) throw GridError(file + ": DataArray \"" + name + "\" is truncated");
  const unsigned char* p = raw.data() + hs;
  const auto n = static_cast<std::size_t>(nbytes);
  if (type == "Float64")
    append_raw<double>(p, n, out);
  else if (type == "Float32")
    append_raw<float>(p, n, out);
  else if (type == "Int32")
    append_raw<std::int32_t>(p, n, out);
  else if (type == "UInt32")
    append_raw<std::uint32_t>(p, n, out);
  else if (type == "Int64")
    append_raw<std::int64_t>(p, n, out);
  else if (type == "UInt64")
    append_raw<std::uint64_t>(p, n, out);
  else if (type == "Int8")
    append_raw<std::int8_t>(p, n, out);
  else if (type == "UInt8")
    append_raw<std::uint8_t>(p, n, out);
  else if (type == "Int16")
    append_raw<std::int16_t>(p, n, out);
  else if (type == "UInt16")
    append_raw<std::uint16_t>(p, n, out);
  else
    throw GridError(file + ": DataArray \"" + name + "\" has unsupported type " + type);
  return out;
}

struct Element {
  std::string tag, body;
};

// Every <DataArray> inside [from, to) of the text.
std::vector<Element> arrays_in(const std::string& text, std::size_t from, std::size_t to) {
  std::vector<Element> out;
  std::size_t pos = from;
  while ((pos = text.find("<DataArray", pos)) != std::string::npos && pos < to) {
    const std::size_t te = text.find('>', pos);
    if (te == std::string::npos) break;
    Element e;
    e.tag = text.substr(pos, te - pos);
    if (text[te - 1] == '/') {
      out.push_back(e);
      pos = te;
      continue;
    }
    const std::size_t be = text.find("</DataArray>", te);
    if (be == std::string::npos) break;
    e.body = text.substr(te + 1, be - te - 1);
    out.push_back(e);
    pos = be;
  }
  return out;
}

}  // namespace

grid::StructuredGrid read_grid_vts(const std::filesystem::path& file) {
  const std::string fname = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw GridError("cannot open grid file " + fname);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find("<VTKFile") == std::string::npos ||
      text.find("StructuredGrid") == std::string::npos)
    throw GridError(fname + " is not a VTK XML StructuredGrid (.vts) file");
  const std::size_t vt = text.find("<VTKFile");
  const std::string vtag = text.substr(vt, text.find('>', vt) - vt);
  if (!attribute(vtag, "compressor").empty())
    throw GridError(fname + ": compressed .vts files are not read; write the grid uncompressed");
  std::string header_type = attribute(vtag, "header_type");
  const std::size_t sg = text.find("<StructuredGrid");
  const std::string sgtag = text.substr(sg, text.find('>', sg) - sg);
  std::istringstream ext(attribute(sgtag, "WholeExtent"));
  std::array<int, 6> e{};
  for (auto& v : e)
    if (!(ext >> v)) throw GridError(fname + ": StructuredGrid has no valid WholeExtent");
  grid::StructuredGrid g;
  g.ni = e[1] - e[0] + 1;
  g.nj = e[3] - e[2] + 1;
  g.nk = e[5] - e[4] + 1;
  if (g.ni < 2 || g.nj < 2 || g.nk < 2)
    throw GridError(fname + ": WholeExtent gives fewer than 2 points in a direction");

  const std::size_t pts = text.find("<Points");
  if (pts == std::string::npos) throw GridError(fname + " has no <Points>");
  const auto parr = arrays_in(text, pts, text.find("</Points>", pts));
  if (parr.empty()) throw GridError(fname + ": <Points> holds no DataArray");
  const auto xyz = read_array(parr[0].tag, parr[0].body, header_type, fname);
  const std::size_t np = static_cast<std::size_t>(g.ni) * static_cast<std::size_t>(g.nj) *
                         static_cast<std::size_t>(g.nk);
  if (xyz.size() != 3 * np)
    throw GridError(fname + ": <Points> holds " + std::to_string(xyz.size()) +
                    " values, the extent needs " + std::to_string(3 * np));
  g.points.resize(np);
  for (std::size_t i = 0; i < np; ++i)
    g.points[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);

  const std::size_t fd = text.find("<FieldData");
  std::vector<Element> fields;
  if (fd != std::string::npos) fields = arrays_in(text, fd, text.find("</FieldData>", fd));
  for (int s = 0; s < 6; ++s) {
    const auto side = static_cast<grid::Side>(s);
    const std::string want = "boundary_" + std::string(grid::to_string(side));
    const Element* found = nullptr;
    for (const auto& f : fields)
      if (attribute(f.tag, "Name") == want) found = &f;
    if (found == nullptr)
      throw GridError(fname + " has no boundary tags for side " +
                      std::string(grid::to_string(side)) + " (FieldData \"" + want +
                      "\"); write the grid with hullopt's .vts writer, which stores the tags");
    const auto vals = read_array(found->tag, found->body, header_type, fname);
    const auto ex = g.side_extent(side);
    if (vals.size() != static_cast<std::size_t>(ex[0]) * static_cast<std::size_t>(ex[1]))
      throw GridError(fname + ": FieldData \"" + want + "\" has " + std::to_string(vals.size()) +
                      " tags, the side has " + std::to_string(ex[0] * ex[1]) + " faces");
    auto& tags = g.tags[static_cast<std::size_t>(s)];
    tags.resize(vals.size());
    for (std::size_t i = 0; i < vals.size(); ++i) {
      const double v = vals[i];
      if (!(v >= 0.0 && v <= static_cast<double>(grid::Boundary::Interior)) ||
          v != static_cast<int>(v))
        throw GridError(fname + ": FieldData \"" + want + "\" holds " + std::to_string(v) +
                        ", not a boundary tag 0…6");
      tags[i] = static_cast<grid::Boundary>(static_cast<int>(v));
    }
  }
  for (const auto& f : fields)
    if (attribute(f.tag, "Name") == "lpp") {
      const auto v = read_array(f.tag, f.body, header_type, fname);
      if (!v.empty() && v[0] > 0.0) g.lpp = v[0];
    }
  g.description = "read from " + fname;
  grid::validate_layout(g);
  return g;
}

namespace detail {

void write_vts(const grid::StructuredGrid& g, const std::filesystem::path& file,
               const std::vector<CellArray>& cells) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file.string());
  os.precision(10);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n";
  os << "<StructuredGrid WholeExtent=\"0 " << g.ni - 1 << " 0 " << g.nj - 1 << " 0 " << g.nk - 1
     << "\">\n<FieldData>\n";
  for (int s = 0; s < 6; ++s) {
    const auto& tags = g.tags[static_cast<std::size_t>(s)];
    os << "<DataArray type=\"UInt8\" Name=\"boundary_"
       << grid::to_string(static_cast<grid::Side>(s)) << "\" NumberOfTuples=\"" << tags.size()
       << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < tags.size(); ++i)
      os << static_cast<int>(tags[i]) << ((i + 1) % 40 == 0 ? '\n' : ' ');
    os << "\n</DataArray>\n";
  }
  os << "<DataArray type=\"Float64\" Name=\"lpp\" NumberOfTuples=\"1\" format=\"ascii\">" << g.lpp
     << "</DataArray>\n";
  os << "</FieldData>\n<Piece Extent=\"0 " << g.ni - 1 << " 0 " << g.nj - 1 << " 0 " << g.nk - 1
     << "\">\n";
  os << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : g.points) os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  os << "</DataArray>\n</Points>\n";
  if (!cells.empty()) {
    os << "<CellData>\n";
    for (const auto& a : cells) {
      os << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
         << a.components << "\" format=\"ascii\">\n";
      for (std::size_t i = 0; i < a.values.size(); ++i)
        os << a.values[i] << ((i + 1) % static_cast<std::size_t>(a.components) == 0 ? '\n' : ' ');
      os << "</DataArray>\n";
    }
    os << "</CellData>\n";
  }
  os << "</Piece>\n</StructuredGrid>\n</VTKFile>\n";
  if (!os) throw std::runtime_error("error writing " + file.string());
}

}  // namespace detail

void write_grid_vts(const grid::StructuredGrid& grid, const std::filesystem::path& file) {
  grid::validate_layout(grid);
  detail::write_vts(grid, file, {});
}

}  // namespace hullopt::rans
