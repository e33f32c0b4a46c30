// Off-wall untangling of a volume grid whose marched lines nearly follow each other
// (docs/grid.md, "Volume grid"): points above the first layer moved to raise the corner Jacobians
// of the failing cells and to unfold faces folded over themselves.
#include "volume_repair.hpp"

#include "face_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hullopt::grid::detail {

using Point3 = Eigen::Vector3d;

namespace {

// Off-wall untangling (untangle_off_wall).
constexpr int kUntangleRounds = 4;           // rounds, the moved region one ring wider each
constexpr int kUntanglePasses = 12;          // Gauss-Seidel passes over the region per round
constexpr double kUntangleTarget = 0.3;      // a point whose cells' min Jacobian reaches this stays
constexpr double kUntangleExpansion = 0.75;  // moves keep expansion ratios below this x the limit
// A point whose faces' smallest fan-triangle cos reaches this (60 deg warp) stays; the gate
// fails a face at cos <= 0 (folded over itself).
constexpr double kUnfoldTarget = 0.5;
// Off-wall expansion relaxation (relax_expansion_off_wall).
constexpr double kRelaxTarget = 0.95;  // a ratio at or below this x the limit stays
constexpr double kRelaxStep = 0.25;    // share of the way to the neighbours' midpoint per move
constexpr int kRelaxSweeps = 200;

// Corner measures of cell (i, j, k), relative to the grid's handedness, accumulated into q (the
// smallest scaled corner Jacobian, as the gate measures it: degenerate polar corners skipped)
// and u (the sum of the negative corner triple products over s3): a corner turned inside out
// keeps a scaled Jacobian of -1 however far the point moves back, u still improves.
void corner_measures(const StructuredGrid& g, int i, int j, int k, int hand, double tiny, double s3,
                     double& q, double& u) {
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const Point3 ei = g.point(i + 1, j + b, k + c) - g.point(i, j + b, k + c),
                     ej = g.point(i + a, j + 1, k + c) - g.point(i + a, j, k + c),
                     ek = g.point(i + a, j + b, k + 1) - g.point(i + a, j + b, k);
        const double li = ei.norm(), lj = ej.norm(), lk = ek.norm();
        if (li < tiny || lj < tiny || lk < tiny) continue;
        const double det = hand * ei.dot(ej.cross(ek));
        q = std::min(q, det / (li * lj * lk));
        u += std::min(0.0, det) / s3;
      }
}

}  // namespace

// Off-wall untangling of a grid that fails the cell or face-pyramid check or has faces folded
// over themselves (the cells on both sides of such a face join the failing ones): where marched
// lines nearly follow each other (behind a propeller aperture the keel lines of the bulb end and of
// the notch above it head along the keel edge between them once the blend turns them towards
// the outer boundary), the points of the failing cells above the first layer (k >= 2, off the
// poles and the outer boundary) and a few rings around them are moved one at a time to raise
// the worst of the smallest corner Jacobian of their cells and the flatness of their faces
// (smallest cos between a fan triangle and the face's area vector), each relative to its target,
// never lowering the corner Jacobian (compass search, step a quarter of the shortest edge,
// halved when no move helps), keel points in y = 0, waterline points in z = 0, port the mirror
// of starboard. Wall and first-layer points never move (first-cell height and wall
// angle unchanged); a grid without failing cells is never touched, nor are the columns over a
// wall-layer cell failing the cell test (a surface grid defect no move above the first layer
// can cure).
// A round's result is kept only when fewer cells plus folded faces fail and no more cells do.
// Returns the failing cells plus folded faces.
int untangle_off_wall(StructuredGrid& g, int nh, const QualityLimits& limits) {
  const int ni = g.ni, nj = g.nj, nk = g.nk;
  const int hand = handedness(g);
  const double tiny = 1e-12 * std::max(1.0, g.lpp);
  const double tol = merge_tolerance(g);
  // Failing cells (cell test and, when gated, face pyramids) in bad, the cells next to a face
  // folded over itself in folded; the count is that of failing cells plus folded faces.
  struct Count {
    int cells = 0, faces = 0;
    [[nodiscard]] int total() const { return cells + faces; }
  };
  std::vector<char> folded;
  auto failing = [&](std::vector<char>& bad) {
    const std::vector<char> pos = positive_cells(g, limits.min_jacobian);
    std::vector<char> pyr;
    if (limits.face_pyramids_in_gate) pyr = pyramid_valid_cells(g);
    bad.assign(pos.size(), 0);
    Count count;
    for (std::size_t c = 0; c < pos.size(); ++c)
      if (!pos[c] || (!pyr.empty() && !pyr[c])) bad[c] = 1, ++count.cells;
    count.faces = static_cast<int>(folded_face_cells(g, limits.max_face_warp_deg, folded));
    return count;
  };
  auto pid = [&](int i, int j, int k) { return static_cast<std::size_t>(i + ni * (j + nj * k)); };
  std::vector<char> bad;
  Count best = failing(bad);
  if (best.total() == 0) return 0;
  // A wall-layer cell failing the cell test sits on an inverted or degenerate wall quad (the
  // surface grid): nothing above the first layer can make it valid, and the column above it
  // fails with it. Those columns (and their neighbours) are left out, but failing cells
  // elsewhere are still untangled: skipping the whole grid made a distant cell (KCS's bow,
  // k 17-27) depend on a wall cell at the other end of the ship. A wall-layer cell failing its
  // face pyramids only (a first layer too thin for its twisted wall quad, KCS at Rn 1.4e7) says
  // nothing about the column above: leaving those out kept 8 bow-pole cells of KCS's
  // self-propulsion grid from being seeded. No wall-layer cell changes here (its points stay
  // put), so the rounds stop once only those fail.
  const std::vector<char> pos0 = positive_cells(g, limits.min_jacobian);
  std::vector<char> dead(static_cast<std::size_t>((ni - 1) * (nj - 1)), 0);
  bool any_dead = false;
  int wall_fails = 0;
  for (int j = 0; j + 1 < nj; ++j)
    for (int i = 0; i + 1 < ni; ++i) {
      wall_fails += bad[static_cast<std::size_t>(i + (ni - 1) * j)] != 0;
      if (!pos0[static_cast<std::size_t>(i + (ni - 1) * j)]) {
        any_dead = true;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di)
            if (i + di >= 0 && i + di + 1 < ni && j + dj >= 0 && j + dj + 1 < nj)
              dead[static_cast<std::size_t>(i + di + (ni - 1) * (j + dj))] = 1;
      }
    }
  auto live = [&](std::size_t c) {
    return !any_dead || !dead[c % static_cast<std::size_t>((ni - 1) * (nj - 1))];
  };
  StructuredGrid best_grid = g;
  std::vector<char> region(g.points.size(), 0);
  // Starboard points only (j >= nh - 1); the port mirror follows.
  auto add = [&](int i, int j, int k) {
    if (j < nh - 1) j = nj - 1 - j;
    if (i < 1 || i > ni - 2 || k < 2 || k > nk - 2) return;
    region[pid(i, j, k)] = 1;
  };
  // Two stages: the failing cells first, by their corner Jacobians alone (as before the folds
  // were repaired, so a grid that ends without folded faces, KVLCC2 coarse, is the same bit for
  // bit), then, where faces are still folded, cells and folds together, from the first stage's
  // best grid and a new region.
  for (const bool unfold : {false, true}) {
    if (unfold) {
      if (best.faces == 0) break;
      g = best_grid;
      failing(bad);
      std::fill(region.begin(), region.end(), 0);
    }
    auto seed = [&](std::size_t c) { return (bad[c] || (unfold && folded[c])) && live(c); };
    bool work = false;
    for (std::size_t c = 0; c < bad.size() && !work; ++c) work = seed(c);
    if (!work) continue;
    for (int round = 0;
         round < kUntangleRounds && (unfold ? best.total() : best.cells) > wall_fails; ++round) {
      std::size_t c = 0;
      for (int k = 0; k + 1 < nk; ++k)
        for (int j = 0; j + 1 < nj; ++j)
          for (int i = 0; i + 1 < ni; ++i, ++c)
            if (seed(c))
              for (int d = 0; d < 8; ++d) add(i + (d & 1), j + ((d >> 1) & 1), k + (d >> 2));
      for (int ring = 0; ring <= round; ++ring) {
        const std::vector<char> r0 = region;
        for (int k = 0; k < nk; ++k)
          for (int j = nh - 1; j < nj; ++j)
            for (int i = 0; i < ni; ++i) {
              if (!r0[pid(i, j, k)]) continue;
              for (int d = -1; d <= 1; d += 2) {
                add(i + d, j, k), add(i, j, k + d);
                add(i, j + d <= nj - 1 ? j + d : j, k);
              }
            }
      }
      for (int pass = 0; pass < kUntanglePasses; ++pass)
        for (int k = 2; k + 1 < nk; ++k)
          for (int j = nh - 1; j < nj; ++j)
            for (int i = 1; i + 1 < ni; ++i) {
              if (!region[pid(i, j, k)]) continue;
              double s3 = 1.0;  // set below, before the first use
              // q, u: the corner measures of the point's cells; w (second stage): the smallest
              // fan-triangle cos of its faces. There the worst of q and w, each relative to its
              // target, leads: a fold (w <= 0) outweighs any cell above its target.
              struct Measure {
                bool unfold = false;
                double q = 1.0, u = 0.0, w = 1.0;
                [[nodiscard]] double score() const {
                  return std::min(std::min(q, kUntangleTarget) / kUntangleTarget,
                                  std::min(w, kUnfoldTarget) / kUnfoldTarget);
                }
                [[nodiscard]] bool done() const {
                  return unfold ? score() >= 1.0 : q >= kUntangleTarget;
                }
                [[nodiscard]] bool better_than(const Measure& o) const {
                  if (unfold) {
                    const double s = score(), so = o.score();
                    if (s > so + 1e-12) return true;
                    if (s < so - 1e-12) return false;
                  }
                  return q > o.q + 1e-12 || (q >= o.q - 1e-12 && u > o.u);
                }
              };
              auto quality = [&] {
                Measure m;
                m.unfold = unfold;
                for (int ck = k - 1; ck <= k; ++ck)
                  for (int cj = std::max(j - 1, nh - 1); cj <= std::min(j, nj - 2); ++cj)
                    for (int ci = i - 1; ci <= i; ++ci)
                      corner_measures(g, ci, cj, ck, hand, tiny, s3, m.q, m.u);
                if (!unfold) return m;
                // The 12 faces through the point (its port mirror's are their mirror images).
                for (int a = -1; a <= 0; ++a)
                  for (int b = -1; b <= 0; ++b) {
                    auto face = [&](int d, int fi, int fj, int fk) {
                      if (fi < 0 || fj < 0 || fk < 0 || fi + (d != 0) >= ni ||
                          fj + (d != 1) >= nj || fk + (d != 2) >= nk)
                        return;
                      const FaceGeo f = index_face(g, d, fi, fj, fk, tol);
                      if (f.real) m.w = std::min(m.w, f.warp_cos);
                    };
                    face(0, i, j + a, k + b);
                    face(1, i + a, j, k + b);
                    face(2, i + a, j + b, k);
                  }
                return m;
              };
              Point3& p = g.point(i, j, k);
              Point3& mirror = g.point(i, nj - 1 - j, k);
              auto set = [&](const Point3& v) {
                p = v;
                if (&mirror != &p) mirror = Point3(v.x(), -v.y(), v.z());
              };
              // Largest ratio of neighbouring edges on the grid lines through the point: a move
              // may not raise it above the gate's limit (nor above what it was, if higher).
              auto expansion = [&] {
                double e = 1.0;
                auto ratio = [&](const Point3& a, const Point3& b, const Point3& c3) {
                  const double l1 = (b - a).norm(), l2 = (c3 - b).norm();
                  if (l1 < tiny || l2 < tiny) return;
                  e = std::max(e, std::max(l1 / l2, l2 / l1));
                };
                for (int o = -2; o <= 0; ++o) {
                  if (i + o >= 0 && i + o + 2 < ni)
                    ratio(g.point(i + o, j, k), g.point(i + o + 1, j, k), g.point(i + o + 2, j, k));
                  if (j + o >= 0 && j + o + 2 < nj)
                    ratio(g.point(i, j + o, k), g.point(i, j + o + 1, k), g.point(i, j + o + 2, k));
                  if (k + o >= 0 && k + o + 2 < nk)
                    ratio(g.point(i, j, k + o), g.point(i, j, k + o + 1), g.point(i, j, k + o + 2));
                }
                return e;
              };
              double step = std::numeric_limits<double>::infinity(), reach = 0.0;
              for (int d = -1; d <= 1; d += 2) {
                const int jj = j + d <= nj - 1 ? j + d : j - 1;
                for (const Point3& o :
                     {g.point(i + d, j, k), g.point(i, j, k + d), g.point(i, jj, k)}) {
                  step = std::min(step, (o - p).norm());
                  reach = std::max(reach, (o - p).norm());
                }
              }
              s3 = std::max(reach * reach * reach, tiny);
              Measure q = quality();
              if (q.done()) continue;
              // Unfolding never lowers the point's smallest corner Jacobian below what it was.
              const double q_floor =
                  unfold ? q.q - 1e-12 : -std::numeric_limits<double>::infinity();
              const double e_max =
                  std::max(kUntangleExpansion * limits.max_expansion_ratio, expansion());
              step *= 0.25;
              const double stop = 1e-3 * step;
              while (step > stop && !q.done()) {
                const Point3 p0 = p;
                Point3 best_p = p0;
                Measure best_q = q;
                for (int axis = 0; axis < 3; ++axis) {
                  if ((axis == 1 && j == nh - 1) || (axis == 2 && j == nj - 1)) continue;
                  for (int sgn = -1; sgn <= 1; sgn += 2) {
                    Point3 t = p0;
                    t[axis] += sgn * step;
                    if (t.z() > 0.0) continue;
                    set(t);
                    if (expansion() > e_max) continue;
                    const Measure qt = quality();
                    if (qt.q >= q_floor && qt.better_than(best_q)) best_q = qt, best_p = t;
                  }
                }
                set(best_p);
                if (best_q.better_than(q))
                  q = best_q;
                else
                  step *= 0.5;
              }
            }
      // Kept only when fewer cells fail (first stage), or fewer cells plus folded faces and no
      // more cells (second stage).
      const Count now = failing(bad);
      if (unfold ? now.total() < best.total() && now.cells <= best.cells : now.cells < best.cells) {
        best = now;
        best_grid = g;
      }
    }
  }
  g = std::move(best_grid);
  return best.total();
}

// Off-wall expansion relaxation: where two neighbouring edges of a grid line differ by more than
// the target ratio at a point above the first layer, that point moves a share of the way towards
// the midpoint of its two neighbours on the line, sweep after sweep, until every such ratio is
// down to the target. Each move is the least that evens the line out, so the displacement fades
// with the excess (along k the band of failing points ends where the ratio falls to the target,
// without a step). A move is not made if it would lower the smallest corner Jacobian of the
// point's cells below min(what it was, kUntangleTarget), or raise any other ratio it changes
// (through the point along the other lines, at its neighbours) above max(what that one was, the
// target). Keel points stay in y = 0, waterline points in z = 0, port is the mirror of
// starboard; wall, first-layer, polar and outer points stay put. Returns the moves made (a point
// may move in several sweeps), or -1 (see below).
int relax_expansion_off_wall(StructuredGrid& g, int nh, const QualityLimits& limits) {
  const int ni = g.ni, nj = g.nj, nk = g.nk;
  const int hand = handedness(g);
  const double tiny = 1e-12 * std::max(1.0, g.lpp);
  const double target = kRelaxTarget * limits.max_expansion_ratio;
  auto inside = [&](int i, int j, int k) {
    return i >= 0 && i < ni && j >= 0 && j < nj && k >= 0 && k < nk;
  };
  // 1 where the triple leaves the grid or has a degenerate edge.
  auto ratio_at = [&](int i, int j, int k, int d, double* l1 = nullptr, double* l2 = nullptr) {
    const int di = d == 0, dj = d == 1, dk = d == 2;
    if (!inside(i - di, j - dj, k - dk) || !inside(i + di, j + dj, k + dk)) return 1.0;
    const Point3& p = g.point(i, j, k);
    const double a = (p - g.point(i - di, j - dj, k - dk)).norm(),
                 b = (g.point(i + di, j + dj, k + dk) - p).norm();
    if (l1) *l1 = a;
    if (l2) *l2 = b;
    if (a < tiny || b < tiny) return 1.0;
    return std::max(a / b, b / a);
  };
  // The ratios a move of the point along line d changes besides the one it cures: through the
  // point along the other two lines, at its two neighbours on line d, and at its four
  // neighbours across d along their lines to it (1 where a triple leaves the grid).
  auto others = [&](int i, int j, int k, int d) {
    std::array<double, 8> e{};
    std::size_t n = 0;
    auto neighbour = [&](int o, int s, int line) {  // the ratio along `line` at i + s e_o
      const int ii = i + s * (o == 0), jj = j + s * (o == 1), kk = k + s * (o == 2);
      e[n++] = inside(ii, jj, kk) ? ratio_at(ii, jj, kk, line) : 1.0;
    };
    for (int o = 0; o < 3; ++o) {
      if (o == d) continue;
      e[n++] = ratio_at(i, j, k, o);
      neighbour(o, -1, o), neighbour(o, 1, o);
    }
    neighbour(d, -1, d), neighbour(d, 1, d);
    return e;
  };
  auto min_jacobian = [&](int i, int j, int k) {
    double q = 1.0, u = 0.0;
    for (int ck = k - 1; ck <= k; ++ck)
      for (int cj = j - 1; cj <= j; ++cj)
        for (int ci = i - 1; ci <= i; ++ci)
          if (inside(ci, cj, ck) && inside(ci + 1, cj + 1, ck + 1))
            corner_measures(g, ci, cj, ck, hand, tiny, 1.0, q, u);
    return q;
  };
  // A ratio over the limit at a point that stays put (wall, first layer, poles, outer
  // boundary) cannot be cured by moving the others: nothing is moved (KCS medium's laid-out bow
  // keel, 13.6 at k = 0: 13 s of sweeps for nothing on its two candidates).
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (k >= 2 && k + 1 < nk && i > 0 && i + 1 < ni) continue;
        for (int d = 0; d < 3; ++d)
          if (ratio_at(i, j, k, d) > limits.max_expansion_ratio) return -1;
      }
  int moved = 0;
  for (int sweep = 0; sweep < kRelaxSweeps; ++sweep) {
    int moves = 0;
    for (int k = 2; k + 1 < nk; ++k)
      for (int j = nh - 1; j < nj; ++j)
        for (int i = 1; i + 1 < ni; ++i)
          for (int d = 0; d < 3; ++d) {
            if (d == 1 && j == nj - 1) continue;  // the waterline row ends the girth line
            double l1 = 0.0, l2 = 0.0;
            if (!(ratio_at(i, j, k, d, &l1, &l2) > target)) continue;
            const int di = d == 0, dj = d == 1, dk = d == 2;
            Point3& p = g.point(i, j, k);
            Point3& mirror = g.point(i, nj - 1 - j, k);
            const Point3 p0 = p;
            const Point3 mid =
                0.5 * (g.point(i - di, j - dj, k - dk) + g.point(i + di, j + dj, k + dk));
            // The share of the way to the midpoint that brings the ratio to just under the
            // target (the long edge shrinks and the short one grows by about share (l - s) / 2).
            const double l = std::max(l1, l2), sh = std::min(l1, l2), aim = 0.99 * target;
            const double share =
                std::min(kRelaxStep, 2.0 * (l - aim * sh) / ((1.0 + aim) * (l - sh)));
            Point3 t = p0 + share * (mid - p0);
            if (j == nh - 1) t.y() = 0.0;
            if (j == nj - 1) t.z() = 0.0;
            if (t.z() > 0.0) continue;
            const double q0 = min_jacobian(i, j, k);
            const std::array<double, 8> e0 = others(i, j, k, d);
            auto set = [&](const Point3& v) {
              p = v;
              if (&mirror != &p) mirror = Point3(v.x(), -v.y(), v.z());
            };
            set(t);
            const std::array<double, 8> e1 = others(i, j, k, d);
            bool raised = false;
            for (std::size_t m = 0; m < e1.size(); ++m)
              raised = raised || e1[m] > std::max(e0[m], target);
            if (raised || min_jacobian(i, j, k) < std::min(q0, kUntangleTarget)) {
              set(p0);
              continue;
            }
            ++moves;
          }
    moved += moves;
    if (moves == 0) break;
  }
  return moved;
}

}  // namespace hullopt::grid::detail
