// IGES read/write through OpenCASCADE 7.6. The file is first checked by our own lexical pass
// (section structure, directory entries, counts of the geometry entities), so that a corrupt file
// becomes an iges::Error before OCCT's parser allocates anything from a garbled count.
#include "hullopt/iges/iges.hpp"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepLib.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2dConvert.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomConvert.hxx>
#include <GeomConvert_ApproxSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_IGESModel.hxx>
#include <IGESData_IGESWriter.hxx>
#include <IGESSelect_WorkLibrary.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Precision.hxx>
#include <ShapeFix_Edge.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColStd_HSequenceOfHAsciiString.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <UnitsMethods.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>

#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

namespace hullopt::iges {
namespace {

// ---------------------------------------------------------------------------------------------
// Errors

// Messages quote bytes of the file, which may be anything: keep them printable and on one line.
std::string one_line(std::string text) {
  for (char& c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u == '\n' || u == '\r' || u == '\t') {
      c = ' ';
    } else if (u < 32 || u == 127) {
      c = '?';
    }
  }
  return text;
}

// "FILE: problem; what to do".
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& problem,
                       const std::string& todo) {
  throw Error(one_line(file.string() + ": " + problem + "; " + todo));
}

// Thrown by the lexical pass; read_iges turns it into an Error naming the file.
struct Corrupt {
  std::string what;
};

// ---------------------------------------------------------------------------------------------
// Lexical pass over the fixed-format ASCII file (IGES 5.3 §2)

struct DirEntry {
  int type = 0;
  int form = 0;
  int param_start = 0;  // first P line, 1-based
  int param_lines = 0;
};

struct Lexed {
  EntityCounts counts;
  int surfaces = 0;  // entities of any surface type
  std::string start_text;
};

// The start section as text: a line that fills all 72 columns continues on the next (that is how
// write_iges splits long text), any other line ends with a newline.
std::string start_text(const std::vector<const std::string*>& lines) {
  std::string out;
  for (size_t k = 0; k < lines.size(); ++k) {
    std::string data = lines[k]->substr(0, 72);
    const bool full = data.back() != ' ';
    while (!data.empty() && data.back() == ' ') data.pop_back();
    out += data;
    if (!full && k + 1 < lines.size()) out += '\n';
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// A byte of the file for a message: 'c', or its code where it is not printable ASCII.
std::string quoted(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 32 && u < 127) return std::string("'") + c + "'";
  return "byte " + std::to_string(u);
}

std::optional<long> parse_int(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.empty()) return 0L;
  size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  if (i == s.size()) return std::nullopt;
  long v = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return std::nullopt;
    v = v * 10 + (s[i] - '0');
    if (v > 1'000'000'000L) return std::nullopt;
  }
  return s[0] == '-' ? -v : v;
}

std::optional<double> parse_real(std::string_view s) {
  std::string t(s);
  for (char& c : t) {
    if (c == 'D' || c == 'd') c = 'E';
  }
  while (!t.empty() && t.back() == ' ') t.pop_back();
  size_t b = t.find_first_not_of(' ');
  if (b == std::string::npos) return 0.0;
  const char* begin = t.c_str() + b;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

// One parameter of a P-section record: a number (kept as text) or a Hollerith string.
struct Param {
  std::string text;
  bool string = false;
};

// Splits free-format parameter text into parameters up to the record delimiter.
std::vector<Param> split_params(const std::string& text, char pd, char rd) {
  std::vector<Param> out;
  size_t i = 0;
  std::string cur;
  bool is_string = false;
  while (i < text.size()) {
    char c = text[i];
    if (c == pd || c == rd) {
      out.push_back({cur, is_string});
      cur.clear();
      is_string = false;
      ++i;
      if (c == rd) return out;
      continue;
    }
    if (c == 'H' && !cur.empty() && !is_string) {
      auto n = parse_int(cur);
      if (n && *n >= 0) {
        size_t len = static_cast<size_t>(*n);
        if (i + 1 + len > text.size()) throw Corrupt{"a string parameter runs past its record"};
        cur = text.substr(i + 1, len);
        is_string = true;
        i += 1 + len;
        continue;
      }
    }
    if (c != ' ') cur.push_back(c);
    ++i;
  }
  throw Corrupt{"a parameter record has no terminating delimiter"};
}

// Delimiters from the first two global-section fields ("1H," / "1H;", or defaults when empty).
std::pair<char, char> delimiters(const std::string& g) {
  char pd = ',';
  char rd = ';';
  size_t pos = 0;
  if (g.rfind("1H", 0) == 0 && g.size() > 3) {
    pd = g[2];
    pos = 3;
  } else if (g.empty() || g[0] != ',') {
    throw Corrupt{"the global section does not start with its delimiters"};
  }
  if (pos >= g.size() || g[pos] != pd) throw Corrupt{"the global section's first field is bad"};
  ++pos;
  if (g.compare(pos, 2, "1H") == 0 && pos + 3 < g.size()) {
    rd = g[pos + 2];
  } else if (pos >= g.size() || g[pos] != pd) {
    throw Corrupt{"the global section's record delimiter is bad"};
  }
  if (pd == rd || pd == ' ' || rd == ' ') throw Corrupt{"the global section's delimiters clash"};
  return {pd, rd};
}

// IGES surface entity types: plane, ruled, revolution, tabulated cylinder, B-spline, offset,
// bounded, trimmed, the 5.3 analytic surfaces, and the B-rep face.
bool surface_type(int type) {
  constexpr int kSurfaces[] = {108, 114, 118, 120, 122, 128, 140, 143,
                               144, 190, 192, 194, 196, 198, 510};
  return std::find(std::begin(kSurfaces), std::end(kSurfaces), type) != std::end(kSurfaces);
}

void count(EntityCounts& c, int type) {
  ++c.total;
  switch (type) {
    case 128:
      ++c.bspline_surface;
      break;
    case 143:
      ++c.bounded_surface;
      break;
    case 144:
      ++c.trimmed_surface;
      break;
    case 141:
      ++c.boundary;
      break;
    case 142:
      ++c.curve_on_surface;
      break;
    case 126:
      ++c.bspline_curve;
      break;
    default:
      ++c.other;
      break;
  }
}

// Checks the parameters of the entity types whose counts drive OCCT's allocations: every count
// must be consistent with the number of parameters present, every pointer must name an entry.
void check_params(const std::vector<Param>& p, const DirEntry& e, size_t n_entries) {
  auto num = [&](size_t i) -> double {
    if (i >= p.size() || p[i].string) throw Corrupt{"a parameter is missing or not a number"};
    auto v = parse_real(p[i].text);
    if (!v) throw Corrupt{"a parameter is not a finite number"};
    return *v;
  };
  auto integer = [&](size_t i, long lo, long hi) -> long {
    if (i >= p.size() || p[i].string) throw Corrupt{"a parameter is missing or not a number"};
    auto v = parse_int(p[i].text);
    if (!v || *v < lo || *v > hi) throw Corrupt{"a count or flag parameter is out of range"};
    return *v;
  };
  auto pointer = [&](size_t i, bool may_be_null) {
    long de = integer(i, -static_cast<long>(2 * n_entries), static_cast<long>(2 * n_entries));
    de = std::labs(de);
    if (de == 0 && may_be_null) return;
    if (de % 2 == 0 || de < 1) throw Corrupt{"a pointer does not name a directory entry"};
  };
  auto all_numbers = [&](size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) num(i);
  };
  const long big = static_cast<long>(p.size());
  const std::string type_name = "entity " + std::to_string(e.type);
  switch (e.type) {
    case 126: {
      long k = integer(1, 1, big), m = integer(2, 1, 25);
      if (m > k) throw Corrupt{type_name + " has a degree above its pole count"};
      long n_knots = k + m + 2, n_poles = k + 1;
      // Up to V0, V1; the plane normal after them is left out by some writers.
      size_t need = static_cast<size_t>(7 + n_knots + 4 * n_poles + 2);
      if (p.size() < need) throw Corrupt{type_name + " has fewer parameters than its counts say"};
      all_numbers(3, std::min(p.size(), need + 3));
      break;
    }
    case 128: {
      long k1 = integer(1, 1, big), k2 = integer(2, 1, big);
      long m1 = integer(3, 1, 25), m2 = integer(4, 1, 25);
      if (m1 > k1 || m2 > k2) throw Corrupt{type_name + " has a degree above its pole count"};
      std::int64_t n_poles = static_cast<std::int64_t>(k1 + 1) * (k2 + 1);
      std::int64_t need = 10 + (k1 + m1 + 2) + (k2 + m2 + 2) + 4 * n_poles + 4;
      if (static_cast<std::int64_t>(p.size()) < need) {
        throw Corrupt{type_name + " has fewer parameters than its counts say"};
      }
      all_numbers(5, static_cast<size_t>(need));
      break;
    }
    case 141: {
      integer(1, 0, 1);
      integer(2, 0, 3);
      pointer(3, false);
      long n = integer(4, 0, big);
      size_t i = 5;
      for (long c = 0; c < n; ++c) {
        pointer(i, false);
        integer(i + 1, 1, 2);
        long k = integer(i + 2, 0, big);
        for (long j = 0; j < k; ++j) pointer(i + 3 + static_cast<size_t>(j), false);
        i += 3 + static_cast<size_t>(k);
      }
      break;
    }
    case 142: {
      integer(1, 0, 3);
      pointer(2, false);
      pointer(3, true);
      pointer(4, true);
      integer(5, 0, 3);
      break;
    }
    case 143: {
      integer(1, 0, 1);
      pointer(2, false);
      long n = integer(3, 0, big);
      for (long j = 0; j < n; ++j) pointer(4 + static_cast<size_t>(j), false);
      break;
    }
    case 144: {
      pointer(1, false);
      integer(2, 0, 1);
      long n2 = integer(3, 0, big);
      pointer(4, true);
      for (long j = 0; j < n2; ++j) pointer(5 + static_cast<size_t>(j), false);
      break;
    }
    case 102: {
      long n = integer(1, 0, big);
      for (long j = 0; j < n; ++j) pointer(2 + static_cast<size_t>(j), false);
      break;
    }
    default:
      break;
  }
}

std::string field(const std::string& line, size_t col, size_t width = 8) {
  return line.substr(col, width);
}

Lexed lex(const std::string& bytes, bool& is_iges) {
  is_iges = false;
  std::vector<std::string> lines;
  {
    size_t start = 0;
    while (start < bytes.size()) {
      size_t end = bytes.find('\n', start);
      if (end == std::string::npos) end = bytes.size();
      std::string line = bytes.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(std::move(line));
      start = end + 1;
    }
    while (!lines.empty() && lines.back().find_first_not_of(' ') == std::string::npos) {
      lines.pop_back();
    }
  }
  if (lines.empty()) throw Corrupt{"the file is empty"};
  if (lines[0].size() < 73 || lines[0][72] != 'S') {
    if (lines[0].size() >= 73 && (lines[0][72] == 'C' || lines[0][72] == 'B')) {
      is_iges = true;
      throw Corrupt{"compressed or binary IGES is not supported"};
    }
    return {};
  }
  is_iges = true;

  // Sections S, G, D, P, T in this order, each line numbered within its section.
  const std::string order = "SGDPT";
  std::map<char, std::vector<const std::string*>> section;
  size_t stage = 0;
  for (size_t n = 0; n < lines.size(); ++n) {
    const std::string& line = lines[n];
    if (line.size() < 80 || line.find_first_not_of(' ', 80) != std::string::npos) {
      throw Corrupt{"line " + std::to_string(n + 1) + " is not an 80-column record"};
    }
    char s = line[72];
    size_t at = order.find(s);
    if (at == std::string::npos || at < stage) {
      throw Corrupt{"line " + std::to_string(n + 1) + " has section letter " + quoted(s) +
                    " out of order"};
    }
    stage = at;
    auto& lines_of = section[s];
    lines_of.push_back(&line);
    auto seq = parse_int(field(line, 73, 7));
    if (!seq || *seq != static_cast<long>(lines_of.size())) {
      throw Corrupt{"line " + std::to_string(n + 1) + " has a bad sequence number"};
    }
  }
  if (section['T'].size() != 1) throw Corrupt{"the terminate section is missing (truncated?)"};
  if (section['G'].empty()) throw Corrupt{"the global section is missing"};
  const std::string& t = *section['T'][0];
  const char* letters = "SGDP";
  for (int k = 0; k < 4; ++k) {
    auto n = parse_int(field(t, static_cast<size_t>(8 * k + 1), 7));
    if (t[static_cast<size_t>(8 * k)] != letters[k] || !n ||
        *n != static_cast<long>(section[letters[k]].size())) {
      throw Corrupt{std::string("the terminate section's ") + letters[k] +
                    " count does not match the file (truncated?)"};
    }
  }

  std::string g;
  for (const std::string* line : section['G']) g += line->substr(0, 72);
  auto [pd, rd] = delimiters(g);

  const auto& d = section['D'];
  const auto& pl = section['P'];
  if (d.size() % 2 != 0) throw Corrupt{"the directory section has an odd number of lines"};
  Lexed out;
  out.start_text = start_text(section['S']);
  const size_t n_entries = d.size() / 2;
  for (size_t k = 0; k < n_entries; ++k) {
    const std::string& a = *d[2 * k];
    const std::string& b = *d[2 * k + 1];
    auto type = parse_int(field(a, 0));
    auto type2 = parse_int(field(b, 0));
    auto start = parse_int(field(a, 8));
    auto nlines = parse_int(field(b, 24));
    auto form = parse_int(field(b, 32));
    const std::string de = "directory entry " + std::to_string(2 * k + 1);
    if (!type || !type2 || *type != *type2 || *type <= 0) throw Corrupt{de + " has a bad type"};
    if (!start || !nlines || !form) throw Corrupt{de + " has a non-numeric field"};
    DirEntry e{static_cast<int>(*type), static_cast<int>(*form), static_cast<int>(*start),
               static_cast<int>(*nlines)};
    if (e.param_start < 1 || e.param_lines < 1 ||
        static_cast<size_t>(e.param_start + e.param_lines - 1) > pl.size()) {
      throw Corrupt{de + " points past the parameter section (truncated?)"};
    }
    std::string text;
    for (int i = 0; i < e.param_lines; ++i) {
      const std::string& line = *pl[static_cast<size_t>(e.param_start - 1 + i)];
      auto back = parse_int(field(line, 64, 8));
      if (!back || *back != static_cast<long>(2 * k + 1)) {
        throw Corrupt{"parameter line " + std::to_string(e.param_start + i) +
                      " does not belong to " + de};
      }
      text += line.substr(0, 64);
    }
    std::vector<Param> params = split_params(text, pd, rd);
    auto first = params.empty() ? std::nullopt : parse_int(params[0].text);
    if (!first || *first != e.type) {
      throw Corrupt{de + " says type " + std::to_string(e.type) +
                    " but its parameters say otherwise"};
    }
    try {
      check_params(params, e, n_entries);
    } catch (const Corrupt& c) {
      throw Corrupt{de + " (type " + std::to_string(e.type) + "): " + c.what};
    }
    count(out.counts, e.type);
    out.surfaces += surface_type(e.type) ? 1 : 0;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// OCCT set-up: its state is process-global, so every use goes through one lock.

std::mutex& occt_mutex() {
  static std::mutex m;
  return m;
}

void prepare_occt(const char* file_unit) {
  static bool initialised = false;
  if (!initialised) {
    IGESControl_Controller::Init();
    // OCCT reports through the default messenger, which prints to stdout: hullopt's output
    // must be its own, and what matters is counted from the check lists instead.
    Message::DefaultMessenger()->ChangePrinters().Clear();
    initialised = true;
  }
  // Our side is always metres, whatever the defaults. The reader scales by this static; the 7.6
  // writer ignores it and UnitsMethods alike (write_iges sets the model's cascade unit), but
  // other OCCT paths consult UnitsMethods, so it is set to match.
  Interface_Static::SetCVal("xstep.cascade.unit", "M");
  UnitsMethods::SetCasCadeLengthUnit(UnitsMethods_LengthUnit_Meter);
  Interface_Static::SetIVal("read.iges.bspline.continuity", 0);  // keep surfaces as in the file
  Interface_Static::SetIVal("read.surfacecurve.mode", 0);        // the file's 2-D/3-D preference
  Interface_Static::SetIVal("read.precision.mode", 0);
  if (file_unit != nullptr) Interface_Static::SetCVal("write.iges.unit", file_unit);
  Interface_Static::SetIVal("write.iges.brep.mode", 0);  // faces, i.e. 144 / 128
}

std::string failure_text(const Standard_Failure& f) {
  const char* m = f.GetMessageString();
  std::string text = f.DynamicType()->Name();
  if (m != nullptr && *m != '\0') text += std::string(": ") + m;
  return text;
}

void count_checks(const Interface_CheckIterator& checks, int& warnings, int& fails) {
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& c = checks.Value();
    if (c.IsNull()) continue;
    warnings += c->NbWarnings();
    fails += c->NbFails();
  }
}

// ---------------------------------------------------------------------------------------------
// OCCT → hullopt

std::vector<double> flat_knots(const TColStd_Array1OfReal& knots,
                               const TColStd_Array1OfInteger& mults) {
  std::vector<double> out;
  for (int i = knots.Lower(); i <= knots.Upper(); ++i) {
    out.insert(out.end(), static_cast<size_t>(mults(i)), knots(i));
  }
  return out;
}

nurbs::Surface to_surface(Handle(Geom_BSplineSurface) s) {
  if (s->IsUPeriodic() || s->IsVPeriodic()) {
    s = Handle(Geom_BSplineSurface)::DownCast(s->Copy());
    if (s->IsUPeriodic()) s->SetUNotPeriodic();
    if (s->IsVPeriodic()) s->SetVNotPeriodic();
  }
  nurbs::Surface out;
  out.degree_u = s->UDegree();
  out.degree_v = s->VDegree();
  out.count_u = s->NbUPoles();
  out.count_v = s->NbVPoles();
  out.knots_u = flat_knots(s->UKnots(), s->UMultiplicities());
  out.knots_v = flat_knots(s->VKnots(), s->VMultiplicities());
  const bool rational = s->IsURational() || s->IsVRational();
  out.poles.resize(static_cast<size_t>(out.count_u) * static_cast<size_t>(out.count_v));
  if (rational) out.weights.resize(out.poles.size());
  for (int i = 0; i < out.count_u; ++i) {
    for (int j = 0; j < out.count_v; ++j) {
      const gp_Pnt& p = s->Pole(i + 1, j + 1);
      out.pole(i, j) = nurbs::Point3(p.X(), p.Y(), p.Z());
      if (rational) out.weights[out.index(i, j)] = s->Weight(i + 1, j + 1);
    }
  }
  return out;
}

nurbs::Curve to_curve(Handle(Geom2d_BSplineCurve) c) {
  if (c->IsPeriodic()) {
    c = Handle(Geom2d_BSplineCurve)::DownCast(c->Copy());
    c->SetNotPeriodic();
  }
  nurbs::Curve out;
  out.degree = c->Degree();
  out.knots = flat_knots(c->Knots(), c->Multiplicities());
  const bool rational = c->IsRational();
  for (int i = 1; i <= c->NbPoles(); ++i) {
    const gp_Pnt2d& p = c->Pole(i);
    out.poles.emplace_back(p.X(), p.Y(), 0.0);
    if (rational) out.weights.push_back(c->Weight(i));
  }
  return out;
}

// The untrimmed B-spline of a face; non-B-spline surfaces are converted over the face's
// parameter bounds (exactly where OCCT can, else approximated in the same parameterization).
Handle(Geom_BSplineSurface) face_bspline(const TopoDS_Face& face, bool& converted) {
  TopLoc_Location loc;
  Handle(Geom_Surface) s = BRep_Tool::Surface(face, loc);
  if (!loc.IsIdentity()) s = Handle(Geom_Surface)::DownCast(s->Transformed(loc.Transformation()));
  while (auto rt = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = rt->BasisSurface();
  converted = false;
  if (auto bs = Handle(Geom_BSplineSurface)::DownCast(s)) return bs;
  converted = true;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  if (s->IsKind(STANDARD_TYPE(Geom_BezierSurface))) return GeomConvert::SurfaceToBSplineSurface(s);
  Handle(Geom_Surface) bounded = new Geom_RectangularTrimmedSurface(s, u0, u1, v0, v1);
  if (s->IsKind(STANDARD_TYPE(Geom_Plane))) return GeomConvert::SurfaceToBSplineSurface(bounded);
  GeomConvert_ApproxSurface approx(bounded, 1e-7, GeomAbs_C2, GeomAbs_C2, 9, 9, 64, 1);
  if (!approx.HasResult()) return {};
  return approx.Surface();
}

// The loops of a face as parameter-space B-splines, each a connected chain in wire order.
std::vector<nurbs::TrimLoop> face_loops(const TopoDS_Face& face, int& warnings) {
  std::vector<nurbs::TrimLoop> loops;
  const TopoDS_Wire outer = BRepTools::OuterWire(face);
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
    const TopoDS_Wire& wire = TopoDS::Wire(w.Current());
    nurbs::TrimLoop loop;
    loop.outer = wire.IsSame(outer);
    for (BRepTools_WireExplorer e(wire, face); e.More(); e.Next()) {
      TopoDS_Edge edge = e.Current();
      double f = 0, l = 0;
      Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
      if (pc.IsNull()) {
        ShapeFix_Edge().FixAddPCurve(edge, face, false);
        pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
      }
      if (pc.IsNull() || !(l > f)) {
        ++warnings;
        continue;
      }
      Handle(Geom2d_BSplineCurve) bs =
          Geom2dConvert::CurveToBSplineCurve(new Geom2d_TrimmedCurve(pc, f, l));
      if (bs.IsNull()) {
        ++warnings;
        continue;
      }
      // CurveOnSurface gives the pcurve in the edge's own sense; walk the loop's sense.
      if (edge.Orientation() == TopAbs_REVERSED) bs->Reverse();
      loop.segments.push_back(to_curve(bs));
    }
    if (!loop.segments.empty()) loops.push_back(std::move(loop));
  }
  return loops;
}

// True where the loops only retrace the surface's parameter rectangle (an untrimmed face).
bool natural_boundary(const std::vector<nurbs::TrimLoop>& loops, const nurbs::Surface& s) {
  if (loops.size() != 1) return false;
  const double du = s.u_max() - s.u_min(), dv = s.v_max() - s.v_min();
  const double tol = 1e-9 * std::max(du, dv);
  double lo_u = 1e300, hi_u = -1e300, lo_v = 1e300, hi_v = -1e300;
  for (const nurbs::Curve& c : loops[0].segments) {
    for (const nurbs::Point3& p : c.poles) {
      bool on = std::abs(p.x() - s.u_min()) < tol || std::abs(p.x() - s.u_max()) < tol ||
                std::abs(p.y() - s.v_min()) < tol || std::abs(p.y() - s.v_max()) < tol;
      if (!on) return false;
      lo_u = std::min(lo_u, p.x());
      hi_u = std::max(hi_u, p.x());
      lo_v = std::min(lo_v, p.y());
      hi_v = std::max(hi_v, p.y());
    }
    // A straight segment between two boundary points may still cut across: demand that both
    // ends share a side.
    const nurbs::Point3& a = c.poles.front();
    const nurbs::Point3& b = c.poles.back();
    bool same_side = (std::abs(a.x() - b.x()) < tol &&
                      (std::abs(a.x() - s.u_min()) < tol || std::abs(a.x() - s.u_max()) < tol)) ||
                     (std::abs(a.y() - b.y()) < tol &&
                      (std::abs(a.y() - s.v_min()) < tol || std::abs(a.y() - s.v_max()) < tol));
    if (!same_side) return false;
  }
  return lo_u < s.u_min() + tol && hi_u > s.u_max() - tol && lo_v < s.v_min() + tol &&
         hi_v > s.v_max() - tol;
}

// True where the face was translated from a bounded (143) or trimmed (144) surface entity.
bool from_bounded_entity(const IGESControl_Reader& reader, const TopoDS_Face& face) {
  const Handle(XSControl_TransferReader)& tr = reader.WS()->TransferReader();
  auto entity = Handle(IGESData_IGESEntity)::DownCast(tr->EntityFromShapeResult(face, 1));
  if (entity.IsNull())
    entity = Handle(IGESData_IGESEntity)::DownCast(tr->EntityFromShapeResult(face, 3));
  if (entity.IsNull()) return false;
  const int type = entity->TypeNumber();
  return type == 143 || type == 144;
}

std::string read_bytes(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    fail(file, "no such file", "check the path");
  }
  if (std::filesystem::is_directory(file, ec)) {
    fail(file, "is a directory, not an IGES file", "give the path of a .igs/.iges file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot be opened for reading", "check its permissions");
  // Sized read rather than istreambuf_iterator (which trips GCC 12's -Wnull-dereference).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) fail(file, "could not be read", "check the disk and the file");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (in.gcount() != size)
    fail(file, "could not be read completely", "check the disk and the file");
  return bytes;
}

// ---------------------------------------------------------------------------------------------
// hullopt → OCCT

bool clamped(const std::vector<double>& knots, int degree) {
  const size_t p = static_cast<size_t>(degree);
  if (knots.size() < 2 * (p + 1)) return false;
  for (size_t i = 1; i <= p; ++i) {
    if (knots[i] != knots[0] || knots[knots.size() - 1 - i] != knots.back()) return false;
  }
  return true;
}

struct KnotArrays {
  std::vector<double> values;
  std::vector<int> counts;
  TColStd_Array1OfReal knots;
  TColStd_Array1OfInteger mults;
  explicit KnotArrays(const std::vector<double>& flat) {
    for (double k : flat) {
      if (!values.empty() && k == values.back()) {
        ++counts.back();
      } else {
        values.push_back(k);
        counts.push_back(1);
      }
    }
    knots.Resize(1, static_cast<int>(values.size()), false);
    mults.Resize(1, static_cast<int>(values.size()), false);
    for (size_t i = 0; i < values.size(); ++i) {
      knots(static_cast<int>(i) + 1) = values[i];
      mults(static_cast<int>(i) + 1) = counts[i];
    }
  }
};

std::string check_surface(const nurbs::Surface& s) {
  if (s.degree_u < 1 || s.degree_v < 1 || s.degree_u > 25 || s.degree_v > 25) {
    return "degree outside 1..25";
  }
  if (s.count_u <= s.degree_u || s.count_v <= s.degree_v) return "too few poles for its degree";
  if (s.poles.size() != static_cast<size_t>(s.count_u) * static_cast<size_t>(s.count_v)) {
    return "pole count does not match count_u x count_v";
  }
  if (!s.weights.empty() && s.weights.size() != s.poles.size()) return "weights do not match poles";
  if (s.knots_u.size() != static_cast<size_t>(s.count_u + s.degree_u + 1) ||
      s.knots_v.size() != static_cast<size_t>(s.count_v + s.degree_v + 1)) {
    return "knot count does not match poles + degree + 1";
  }
  if (!std::is_sorted(s.knots_u.begin(), s.knots_u.end()) ||
      !std::is_sorted(s.knots_v.begin(), s.knots_v.end())) {
    return "knots are not non-decreasing";
  }
  if (!clamped(s.knots_u, s.degree_u) || !clamped(s.knots_v, s.degree_v)) {
    return "knots are not clamped (end multiplicity degree + 1)";
  }
  for (double w : s.weights) {
    if (!(w > 0.0) || !std::isfinite(w)) return "a weight is not positive";
  }
  for (const auto& p : s.poles) {
    if (!p.allFinite()) return "a pole is not finite";
  }
  return {};
}

std::string check_curve(const nurbs::Curve& c) {
  if (c.degree < 1 || c.degree > 25) return "degree outside 1..25";
  if (c.poles.size() < static_cast<size_t>(c.degree) + 1) return "too few poles for its degree";
  if (c.knots.size() != c.poles.size() + static_cast<size_t>(c.degree) + 1) {
    return "knot count does not match poles + degree + 1";
  }
  if (!std::is_sorted(c.knots.begin(), c.knots.end())) return "knots are not non-decreasing";
  if (!clamped(c.knots, c.degree)) return "knots are not clamped";
  if (!c.weights.empty() && c.weights.size() != c.poles.size()) return "weights do not match";
  return {};
}

Handle(Geom_BSplineSurface) to_occt(const nurbs::Surface& s) {
  TColgp_Array2OfPnt poles(1, s.count_u, 1, s.count_v);
  TColStd_Array2OfReal weights(1, s.count_u, 1, s.count_v);
  for (int i = 0; i < s.count_u; ++i) {
    for (int j = 0; j < s.count_v; ++j) {
      const nurbs::Point3& p = s.pole(i, j);
      poles(i + 1, j + 1) = gp_Pnt(p.x(), p.y(), p.z());
      weights(i + 1, j + 1) = s.weight(i, j);
    }
  }
  KnotArrays ku(s.knots_u), kv(s.knots_v);
  if (s.rational()) {
    return new Geom_BSplineSurface(poles, weights, ku.knots, kv.knots, ku.mults, kv.mults,
                                   s.degree_u, s.degree_v);
  }
  return new Geom_BSplineSurface(poles, ku.knots, kv.knots, ku.mults, kv.mults, s.degree_u,
                                 s.degree_v);
}

Handle(Geom2d_BSplineCurve) to_occt(const nurbs::Curve& c) {
  const int n = static_cast<int>(c.poles.size());
  TColgp_Array1OfPnt2d poles(1, n);
  TColStd_Array1OfReal weights(1, n);
  for (int i = 0; i < n; ++i) {
    poles(i + 1) =
        gp_Pnt2d(c.poles[static_cast<size_t>(i)].x(), c.poles[static_cast<size_t>(i)].y());
    weights(i + 1) = c.weight(static_cast<size_t>(i));
  }
  KnotArrays k(c.knots);
  if (c.rational()) return new Geom2d_BSplineCurve(poles, weights, k.knots, k.mults, c.degree);
  return new Geom2d_BSplineCurve(poles, k.knots, k.mults, c.degree);
}

// Signed area of a loop's control polygons in (u, v): the sign is the loop's sense.
double signed_area(const nurbs::TrimLoop& loop) {
  double a = 0.0;
  for (const nurbs::Curve& c : loop.segments) {
    for (size_t i = 0; i + 1 < c.poles.size(); ++i) {
      a += c.poles[i].x() * c.poles[i + 1].y() - c.poles[i + 1].x() * c.poles[i].y();
    }
  }
  return 0.5 * a;
}

TopoDS_Wire make_wire(const nurbs::TrimLoop& loop, const Handle(Geom_Surface) & surface) {
  BRep_Builder builder;
  TopoDS_Wire wire;
  builder.MakeWire(wire);
  const size_t n = loop.segments.size();
  std::vector<Handle(Geom2d_BSplineCurve)> curves;
  for (const nurbs::Curve& c : loop.segments) curves.push_back(to_occt(c));
  // One vertex per joint, shared by the two segments that meet there, so the chain is closed
  // by construction; its tolerance covers the gap the caller left.
  std::vector<TopoDS_Vertex> joints(n);
  for (size_t k = 0; k < n; ++k) {
    const auto& prev = curves[(k + n - 1) % n];
    const auto& next = curves[k];
    gp_Pnt2d a = prev->Value(prev->LastParameter());
    gp_Pnt2d b = next->Value(next->FirstParameter());
    gp_Pnt pa = surface->Value(a.X(), a.Y());
    gp_Pnt pb = surface->Value(b.X(), b.Y());
    builder.MakeVertex(joints[k], pb, std::max(Precision::Confusion(), 2.0 * pa.Distance(pb)));
  }
  for (size_t k = 0; k < n; ++k) {
    const auto& c = curves[k];
    BRepBuilderAPI_MakeEdge me(c, surface, joints[k], joints[(k + 1) % n], c->FirstParameter(),
                               c->LastParameter());
    if (!me.IsDone()) throw Corrupt{"a trim segment could not be made into an edge"};
    builder.Add(wire, me.Edge());
  }
  wire.Closed(true);
  return wire;
}

TopoDS_Face make_face(const nurbs::Patch& patch, const Handle(Geom_BSplineSurface) & surface) {
  std::vector<TopoDS_Wire> outers, holes;
  for (const nurbs::TrimLoop& loop : patch.loops) {
    if (loop.segments.empty()) continue;
    TopoDS_Wire w = make_wire(loop, surface);
    // OCCT wants the outer boundary counter-clockwise in (u, v) and holes clockwise.
    const double area = signed_area(loop);
    if ((loop.outer && area < 0.0) || (!loop.outer && area > 0.0)) w.Reverse();
    (loop.outer ? outers : holes).push_back(w);
  }
  if (outers.size() != 1) throw Corrupt{"a trimmed patch needs exactly one outer loop"};
  BRepBuilderAPI_MakeFace mf(surface, outers[0], true);
  for (const TopoDS_Wire& h : holes) mf.Add(h);
  if (!mf.IsDone()) throw Corrupt{"the trim loops do not make a face"};
  TopoDS_Face face = mf.Face();
  BRepLib::BuildCurves3d(face);
  return face;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

double unit_in_metres(Unit unit) {
  switch (unit) {
    case Unit::metre:
      return 1.0;
    case Unit::millimetre:
      return 0.001;
    case Unit::centimetre:
      return 0.01;
    case Unit::inch:
      return 0.0254;
    case Unit::foot:
      return 0.3048;
  }
  return 1.0;
}

const char* unit_name(Unit unit) {
  switch (unit) {
    case Unit::metre:
      return "M";
    case Unit::millimetre:
      return "MM";
    case Unit::centimetre:
      return "CM";
    case Unit::inch:
      return "IN";
    case Unit::foot:
      return "FT";
  }
  return "M";
}

IgesModel read_iges(const std::filesystem::path& file) {
  const std::string bytes = read_bytes(file);
  IgesModel model;
  int surfaces = 0;
  try {
    bool is_iges = false;
    Lexed lexed = lex(bytes, is_iges);
    if (!is_iges) {
      fail(file, "not an IGES file (no fixed-format start section)",
           "give an ASCII IGES (.igs/.iges) file");
    }
    model.entities = lexed.counts;
    model.description = lexed.start_text;
    surfaces = lexed.surfaces;
  } catch (const Corrupt& c) {
    fail(file, "corrupt or truncated IGES: " + c.what, "re-export the file from the CAD system");
  }

  std::lock_guard<std::mutex> lock(occt_mutex());
  try {
    prepare_occt(nullptr);
    IGESControl_Reader reader;
    // OCCT 7.6 reads IGES from a path only (its ReadStream is STEP-only).
    const std::string name = file.string();
    if (reader.ReadFile(name.c_str()) != IFSelect_RetDone) {
      fail(file, "OCCT could not parse the IGES data", "re-export the file from the CAD system");
    }
    count_checks(reader.WS()->ModelCheckList(), model.warnings, model.fails);
    const IGESData_GlobalSection& gs = reader.IGESModel()->GlobalSection();
    model.unit_to_metre = gs.UnitValue();  // file unit in cascade units, i.e. metres here
    if (!gs.UnitName().IsNull()) model.unit_name = gs.UnitName()->ToCString();
    if (!(model.unit_to_metre > 0.0) || !std::isfinite(model.unit_to_metre)) {
      fail(file, "the global section's length unit is invalid", "fix the unit flag (field 14)");
    }

    reader.TransferRoots();
    count_checks(reader.WS()->TransferReader()->LastCheckList(), model.warnings, model.fails);
    for (int s = 1; s <= reader.NbShapes(); ++s) {
      for (TopExp_Explorer f(reader.Shape(s), TopAbs_FACE); f.More(); f.Next()) {
        const TopoDS_Face& face = TopoDS::Face(f.Current());
        ++model.faces;
        // One bad face is a fail of that face, not of the file.
        try {
          TopoDS_Face forward = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
          bool converted = false;
          Handle(Geom_BSplineSurface) bs = face_bspline(forward, converted);
          if (bs.IsNull()) {
            ++model.fails;
            continue;
          }
          nurbs::Patch patch;
          patch.surface = to_surface(bs);
          patch.loops = face_loops(forward, model.warnings);
          // A bare 128 gets OCCT's natural-boundary wire: that is no trim. A 143/144 keeps the
          // boundary the file gave it, even where it retraces the parameter rectangle.
          if (!from_bounded_entity(reader, face) && natural_boundary(patch.loops, patch.surface)) {
            patch.loops.clear();
          }
          if (converted) ++model.converted_surfaces;
          if (patch.trimmed()) ++model.trimmed_faces;
          model.patches.push_back(std::move(patch));
          model.reversed.push_back(face.Orientation() == TopAbs_REVERSED);
        } catch (const Standard_Failure&) {
          ++model.fails;
        }
      }
    }
  } catch (const Standard_Failure& e) {
    fail(file, "the IGES translator failed (" + failure_text(e) + ")",
         "re-export the file from the CAD system");
  } catch (const std::bad_alloc&) {
    fail(file, "ran out of memory while translating", "check that the file is not corrupt");
  }
  if (model.patches.empty()) {
    if (surfaces == 0) {
      fail(file,
           "no surface in the file (" + std::to_string(model.entities.total) +
               " entities, none a surface)",
           "export the hull as surfaces (IGES 128/143/144), not as curves or points");
    }
    fail(file, "none of its " + std::to_string(surfaces) + " surface entities could be translated",
         "re-export the file from the CAD system");
  }
  return model;
}

void write_iges(const std::filesystem::path& file, const std::vector<nurbs::Patch>& patches,
                const WriteOptions& options) {
  if (patches.empty()) fail(file, "nothing to write (no patches)", "pass at least one patch");
  for (size_t k = 0; k < patches.size(); ++k) {
    std::string why = check_surface(patches[k].surface);
    for (const nurbs::TrimLoop& loop : patches[k].loops) {
      for (const nurbs::Curve& c : loop.segments) {
        if (why.empty()) {
          std::string w = check_curve(c);
          if (!w.empty()) why = "a trim curve: " + w;
        }
      }
    }
    if (!why.empty()) {
      fail(file, "cannot write patch " + std::to_string(k) + ": " + why,
           "fix the patch before export");
    }
  }

  const std::filesystem::path tmp =
      file.parent_path() / (file.filename().string() + ".tmp" + std::to_string(::getpid()));
  std::lock_guard<std::mutex> lock(occt_mutex());
  try {
    const char* unit = unit_name(options.unit);
    prepare_occt(unit);
    Interface_Static::SetCVal("write.iges.header.author", options.author.c_str());
    IGESControl_Writer writer(unit, 0);
    // The 7.6 writer scales by the file unit over the model's global-section cascade unit, which
    // starts at 1 (mm) whatever xstep.cascade.unit says: tell it our lengths are metres.
    IGESData_GlobalSection gs = writer.Model()->GlobalSection();
    gs.SetCascadeUnit(1000.0);
    writer.Model()->SetGlobalSection(gs);
    for (size_t k = 0; k < patches.size(); ++k) {
      const nurbs::Patch& patch = patches[k];
      Handle(Geom_BSplineSurface) surface = to_occt(patch.surface);
      bool ok = false;
      if (!patch.trimmed()) {
        ok = writer.AddGeom(surface);
      } else {
        try {
          ok = writer.AddShape(make_face(patch, surface));
        } catch (const Corrupt& c) {
          fail(file, "cannot write patch " + std::to_string(k) + ": " + c.what,
               "check its trim loops (closed chains, one outer loop)");
        }
      }
      if (!ok) {
        fail(file, "OCCT refused patch " + std::to_string(k), "check the patch geometry");
      }
    }
    if (!options.description.empty()) {
      // Start-section records hold 72 characters; longer lines continue on the next record.
      Handle(TColStd_HSequenceOfHAsciiString) lines = new TColStd_HSequenceOfHAsciiString;
      std::istringstream text(options.description);
      for (std::string line; std::getline(text, line);) {
        for (char& c : line) {
          if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = ' ';
        }
        // A line that exactly fills its last record gets a blank one after it, which ends it;
        // an empty line is a blank record too (OCCT drops empty strings).
        const bool exact = !line.empty() && line.size() % 72 == 0;
        if (line.empty()) line = " ";
        do {
          lines->Append(new TCollection_HAsciiString(line.substr(0, 72).c_str()));
          line = line.size() > 72 ? line.substr(72) : std::string();
        } while (!line.empty());
        if (exact) lines->Append(new TCollection_HAsciiString(" "));
      }
      writer.Model()->SetStartSection(lines, false);
    }
    writer.ComputeModel();
    // IGESControl_Writer::Write prints 10 significant digits; 17 keep every double exactly.
    IGESData_IGESWriter iw(writer.Model());
    iw.FloatWriter().SetFormat("%.16E");
    iw.SendModel(IGESSelect_WorkLibrary::DefineProtocol());
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        fail(file, "cannot create " + tmp.string(), "check the folder exists and is writable");
      if (!iw.Print(out)) fail(file, "OCCT failed to format the IGES data", "report this");
      out.close();
      if (!out) fail(file, "writing failed (disk full?)", "free space and write again");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
    if (ec) fail(file, "cannot replace the file: " + ec.message(), "check permissions");
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    try {
      throw;
    } catch (const Standard_Failure& e) {
      fail(file, "the IGES writer failed (" + failure_text(e) + ")", "check the patch geometry");
    } catch (const std::bad_alloc&) {
      fail(file, "ran out of memory while writing", "write fewer or smaller patches");
    }
  }
}

}  // namespace hullopt::iges

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer hook for every program that links this library (ASan builds only). OCCT 7.6
// leaks a few hundred bytes of static state in IGESControl_Controller::Init and its temporary
// arrays when a B-spline constructor throws on corrupt input; none of it is ours, and none of it
// grows with use. Leaks of OCCT-allocated memory are therefore not reported.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libTKernel.so\nleak:libTKMath.so\nleak:libTKG3d.so\nleak:libTKG2d.so\n"
         "leak:libTKIGES.so\nleak:libTKXSBase.so\n";
}
#endif
