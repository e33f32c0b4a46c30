#include "hullopt/nurbs/frame.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "hullopt/nurbs/evaluate.hpp"
#include "hullopt/nurbs/intersect.hpp"
#include "hullopt/nurbs/tessellate.hpp"

namespace hullopt::nurbs {
namespace {

struct Box {
  Point3 lo = Point3::Constant(std::numeric_limits<double>::infinity());
  Point3 hi = -Point3::Constant(std::numeric_limits<double>::infinity());
  void add(const Point3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// Bounding box of the used (trimmed) part of the patches: tessellation vertices inside the trim.
Box sample_box(const std::vector<Patch>& patches) {
  Box b;
  for (const Patch& p : patches) {
    Mesh m;
    tessellate(p, 1e-4, m);
    const auto polygons = trim_polygons(p);
    for (size_t k = 0; k < m.vertices.size(); ++k)
      if (inside_trim(polygons, m.uv[k])) b.add(m.vertices[k]);
  }
  return b;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Parses "-x,y,z": row r of the matrix maps file coordinates to ship axis r.
Eigen::Matrix3d parse_axes(const std::string& spec) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  std::stringstream in(spec);
  std::string tok;
  int row = 0;
  std::array<bool, 3> used{};
  while (std::getline(in, tok, ',')) {
    if (row > 2) break;
    double sign = 1.0;
    if (!tok.empty() && (tok[0] == '-' || tok[0] == '+')) {
      sign = tok[0] == '-' ? -1.0 : 1.0;
      tok = tok.substr(1);
    }
    if (tok.size() != 1 || tok[0] < 'x' || tok[0] > 'z')
      throw FrameError("--axes '" + spec + "': each entry must be a signed file axis, e.g. -x,y,z");
    const int col = tok[0] - 'x';
    if (used[static_cast<size_t>(col)])
      throw FrameError("--axes '" + spec + "': an axis is used twice");
    used[static_cast<size_t>(col)] = true;
    r(row++, col) = sign;
  }
  if (row != 3)
    throw FrameError("--axes '" + spec +
                     "': give three entries for ship x (aft), y (starboard), z (up)");
  return r;
}

void transform(std::vector<Patch>& patches, const Eigen::Matrix3d& r, const Point3& t) {
  for (Patch& p : patches)
    for (Point3& q : p.surface.poles) q = r * q + t;
}

// Lowest z of the points at the extreme ends in x: the bow's extreme point (bulb or forefoot)
// lies far lower than the stern's (transom or counter).
double end_height(const Mesh& m, double x_end, double band) {
  double z = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < m.vertices.size(); ++i)
    if (std::abs(m.vertices[i].x() - x_end) <= band) z = std::min(z, m.vertices[i].z());
  return z;
}

}  // namespace

Patch reverse_u(const Patch& patch) {
  Patch out = patch;
  Surface& s = out.surface;
  const double a = s.u_min(), b = s.u_max();
  for (int i = 0; i < s.count_u; ++i)
    for (int j = 0; j < s.count_v; ++j) {
      s.pole(i, j) = patch.surface.pole(s.count_u - 1 - i, j);
      if (s.rational()) s.weights[s.index(i, j)] = patch.surface.weight(s.count_u - 1 - i, j);
    }
  for (size_t k = 0; k < s.knots_u.size(); ++k)
    s.knots_u[k] = a + b - patch.surface.knots_u[s.knots_u.size() - 1 - k];
  for (TrimLoop& loop : out.loops)
    for (Curve& c : loop.segments)
      for (Point3& q : c.poles) q.x() = a + b - q.x();
  return out;
}

void orient_outward(HullSurface& hull) {
  Mesh mesh;
  const double size = [&] {
    Box b;
    for (const Patch& p : hull.patches)
      for (const Point3& q : p.surface.poles) b.add(q);
    return (b.hi - b.lo).norm();
  }();
  const double chord = 2e-4 * size;
  for (size_t i = 0; i < hull.patches.size(); ++i)
    tessellate(hull.patches[i], chord, mesh, static_cast<int>(i));
  // On a half body the rays below never cross y = 0, so the starboard half alone is enough.
  const auto crossings = [&](const Point3& o, const Point3& d) {
    int count = 0;
    for (const auto& t : mesh.triangles) {
      const Point3& a = mesh.vertices[static_cast<size_t>(t[0])];
      const Point3 e1 = mesh.vertices[static_cast<size_t>(t[1])] - a;
      const Point3 e2 = mesh.vertices[static_cast<size_t>(t[2])] - a;
      const Point3 pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-300) continue;
      const Point3 tv = o - a;
      const double u = tv.dot(pv) / det;
      if (u < 0 || u > 1) continue;
      const Point3 qv = tv.cross(e1);
      const double v = d.dot(qv) / det;
      if (v < 0 || u + v > 1) continue;
      const double dist = e2.dot(qv) / det;
      // The tessellation lies up to `chord` off the surface: a ray into the hull from a convex
      // face (down from the top of KCS's bulb) crossed the face's own chords just below its start,
      // so the parity flipped and the face was turned inwards (0.1 % of KCS's ∇). Crossings that
      // close are the start's own face or seam, not the far side of the hull.
      if (dist <= 3.0 * chord) continue;
      if ((o + dist * d).z() > 0.0) continue;  // only the underwater hull closes the volume
      ++count;
    }
    return count;
  };
  for (size_t pi = 0; pi < hull.patches.size(); ++pi) {
    const Patch& patch = hull.patches[pi];
    const auto polygons = trim_polygons(patch);
    const Surface& s = patch.surface;
    int votes = 0;
    for (int a = 1; a < 8; ++a)
      for (int b = 1; b < 8; ++b) {
        const double u = s.u_min() + (s.u_max() - s.u_min()) * a / 8.0;
        const double v = s.v_min() + (s.v_max() - s.v_min()) * b / 8.0;
        if (!inside_trim(polygons, {u, v})) continue;
        const auto d = derivatives(s, u, v, 1);
        const Point3 n = d.su.cross(d.sv);
        if (n.norm() == 0.0 || d.s.z() >= -1e-6 * size) continue;
        const Point3 nn = n.normalized();
        // Directions that cross neither the waterplane (z = 0) nor, on a half body, the
        // centreplane.
        std::vector<Point3> dirs{{1, 0, 0}, {-1, 0, 0}, {0, 0, -1}};
        // Away from the centreplane is always allowed; towards it only on a full body.
        const double out = d.s.y() >= 0 ? 1.0 : -1.0;
        if (!hull.half_body || d.s.y() > 1e-6 * size) dirs.emplace_back(0, out, 0);
        if (!hull.half_body) dirs.emplace_back(0, -out, 0);
        Point3 best = dirs[0];
        for (const Point3& dir : dirs)
          if (std::abs(dir.dot(nn)) > std::abs(best.dot(nn))) best = dir;
        if (std::abs(best.dot(nn)) < 0.3) continue;
        // Odd crossings beyond the point: the ray starts inside, so it points into the hull.
        const bool into = crossings(d.s + 1e-7 * size * best, best) % 2 == 1;
        const bool normal_along_ray = best.dot(nn) > 0;
        votes += (normal_along_ray != into) ? 1 : -1;
      }
    if (votes < 0) hull.patches[pi] = reverse_u(hull.patches[pi]);
  }
}

HullSurface to_ship_frame(std::vector<Patch> patches, const FrameOptions& opt,
                          FrameReport& report) {
  if (patches.empty()) throw FrameError("the file has no surface to build a hull from");
  const Box box0 = sample_box(patches);
  const Point3 ext = box0.hi - box0.lo;
  Eigen::Matrix3d r;
  if (opt.axes == "auto") {
    int lon = 0;
    for (int k = 1; k < 3; ++k)
      if (ext[k] > ext[lon]) lon = k;
    if (lon == 2)
      throw FrameError("the longest extent is vertical (z): give --axes, e.g. --axes -x,y,z");
    const int tra = lon == 0 ? 1 : 0;
    r = Eigen::Matrix3d::Zero();
    r(0, lon) = 1.0;
    r(1, tra) = 1.0;
    r(2, 2) = 1.0;
    report.lines.push_back(std::string("axes: file ") + char('x' + lon) +
                           " longitudinal (longest extent), " + char('x' + tra) +
                           " transverse, z up (auto)");
  } else {
    r = parse_axes(opt.axes);
    report.lines.push_back("axes: " + opt.axes + " (given)");
  }
  transform(patches, r, Point3::Zero());
  Box box = sample_box(patches);

  // Bow at the end whose extreme point lies lowest; ship x must grow aft.
  if (opt.axes == "auto") {
    Mesh m;
    for (size_t i = 0; i < patches.size(); ++i)
      tessellate(patches[i], 1e-4 * (box.hi - box.lo).norm(), m, static_cast<int>(i));
    const double band = 0.01 * (box.hi.x() - box.lo.x());
    const double z_lo_end = end_height(m, box.lo.x(), band),
                 z_hi_end = end_height(m, box.hi.x(), band);
    if (z_hi_end < z_lo_end) {  // bow at +x: ship x = -file x (turn about z to stay right-handed)
      Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
      flip(0, 0) = -1.0;
      flip(1, 1) = -1.0;
      transform(patches, flip, Point3::Zero());
      r = flip * r;
      report.lines.push_back(
          "bow: at the file's +longitudinal end (its extreme point is lower), x reversed");
    } else {
      report.lines.push_back("bow: at the file's -longitudinal end (its extreme point is lower)");
    }
    box = sample_box(patches);
  }

  // Half or full body, and the side.
  const double span_y = box.hi.y() - box.lo.y();
  const double tol_y = 1e-2 * span_y;  // shipyard files leave centreline vertices mm off y = 0
  bool half = false;
  if (opt.body == FrameOptions::Body::half) {
    half = true;
  } else if (opt.body == FrameOptions::Body::full) {
    half = false;
  } else {
    half = std::abs(box.lo.y()) <= tol_y || std::abs(box.hi.y()) <= tol_y;
    if (!half && std::abs(box.lo.y() + box.hi.y()) > 0.05 * span_y)
      throw FrameError(
          "the hull is neither a half body on a centreplane y = 0 nor symmetric about it "
          "(y from " +
          fmt(box.lo.y()) + " to " + fmt(box.hi.y()) + " m): check --axes or give --body");
  }
  if (half) {
    if (std::abs(box.lo.y()) > tol_y && std::abs(box.hi.y()) > tol_y)
      throw FrameError("--body half: the patches do not touch a centreplane y = 0 (y from " +
                       fmt(box.lo.y()) + " to " + fmt(box.hi.y()) + " m)");
    if (box.hi.y() <= tol_y) {  // port half: mirror onto starboard
      Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
      mirror(1, 1) = -1.0;
      transform(patches, mirror, Point3::Zero());
      report.lines.push_back("body: half (port side in the file, mirrored onto starboard)");
    } else {
      report.lines.push_back("body: half (starboard side); the port side is its mirror");
    }
    box = sample_box(patches);
  } else {
    report.lines.push_back("body: full");
  }

  // Design waterline.
  const double keel = box.lo.z();
  double z_wl = 0.0;
  if (opt.waterline && opt.draft) throw FrameError("give either --draft or --waterline, not both");
  if (opt.waterline) {
    z_wl = *opt.waterline;
    report.lines.push_back("waterline: z = " + fmt(z_wl) + " m in the file (given)");
  } else if (opt.draft) {
    z_wl = keel + *opt.draft;
    report.lines.push_back("waterline: keel at " + fmt(keel) + " m + draft " + fmt(*opt.draft) +
                           " m (given)");
  } else if (keel < -0.05 * (box.hi.z() - keel) && box.hi.z() > 0.0) {
    z_wl = 0.0;
    report.lines.push_back(
        "waterline: z = 0 of the file (keel below and hull above it, ship frame)");
  } else {
    throw FrameError("cannot tell the design waterline: the file's keel is at z = " + fmt(keel) +
                     " m; give --draft T (m above the keel) or --waterline Z");
  }
  const double draft = z_wl - keel;
  const double depth = box.hi.z() - keel;
  if (!(draft > 0.0) || draft > depth * 1.0000001)
    throw FrameError("absurd draft " + fmt(draft) + " m: the hull reaches from the keel to " +
                     fmt(depth) + " m above it; the waterline must lie inside");

  // Perpendiculars: AP given, else at the file origin when it lies on the hull, else the
  // aft end of the design waterline; Lpp given, else the waterline length.
  transform(patches, Eigen::Matrix3d::Identity(), Point3(0, 0, -z_wl));
  box = sample_box(patches);
  double wl_fwd = std::numeric_limits<double>::infinity(), wl_aft = -wl_fwd;
  for (const Patch& p : patches)
    for (const auto& pl : plane_section(p, {{0, 0, -1e-9 * depth}, {0, 0, 1}}, 8))
      for (const Point3& q : pl.points) {
        wl_fwd = std::min(wl_fwd, q.x());
        wl_aft = std::max(wl_aft, q.x());
      }
  if (!std::isfinite(wl_fwd)) throw FrameError("the hull does not cross its design waterline");
  // The AP: given; else the file's longitudinal origin when it lies on the hull near the aft end
  // of the waterline (shipyard files commonly put it there); else the aft end of the waterline.
  // The FP: Lpp forward of the AP when Lpp is given; else where the design waterline ends forward
  // (the stem at the DWL), which is the FP of most hulls whose bulb stays below the waterline.
  const double length = box.hi.x() - box.lo.x();
  double x_ap = wl_aft;
  if (opt.ap) {
    x_ap = *opt.ap;
    report.lines.push_back("AP: at longitudinal coordinate " + fmt(x_ap) + " m (given)");
  } else if (box.lo.x() < 0.0 && box.hi.x() > 0.0 && std::abs(wl_aft) < 0.06 * length) {
    x_ap = 0.0;
    report.lines.push_back(
        "AP: at the file's longitudinal origin (it lies on the hull near the aft end of the "
        "waterline)");
  } else {
    report.lines.push_back(
        "AP: at the aft end of the design waterline (no AP in the file; give --ap)");
  }
  double lpp = 0.0;
  if (opt.lpp) {
    lpp = *opt.lpp;
    report.lines.push_back("Lpp: " + fmt(lpp) + " m (given)");
  } else {
    lpp = x_ap - wl_fwd;
    report.lines.push_back(
        "Lpp: " + fmt(lpp) +
        " m (AP to the forward end of the design waterline; give --lpp to set it)");
  }
  if (!(lpp > 0.2 * length) || lpp > 1.5 * length)
    throw FrameError("absurd Lpp " + fmt(lpp) + " m for a hull " + fmt(length) +
                     " m long: give --lpp (m)");
  transform(patches, Eigen::Matrix3d::Identity(), Point3(lpp - x_ap, 0, 0));

  HullSurface hull;
  hull.patches = std::move(patches);
  hull.lpp = lpp;
  hull.draft = draft;
  hull.half_body = half;
  orient_outward(hull);
  return hull;
}

}  // namespace hullopt::nurbs
