#include "hullopt/selfprop/body_force.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hullopt::selfprop {

namespace {

struct DiskFrame {
  Eigen::Vector3d centre, axis, up, side, spin;
};

DiskFrame frame(const PropellerGeometry& g) {
  DiskFrame f;
  f.centre = g.centre;
  f.axis = g.shaft_direction.normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - f.axis.z() * f.axis;
  if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitY() - f.axis.y() * f.axis;
  f.up = up.normalized();
  f.side = f.up.cross(f.axis);
  f.spin = g.spin_axis();
  return f;
}

double shape_axial(double rs) {
  return rs * std::sqrt(std::max(0.0, 1.0 - rs));
}
double shape_tangential(double rs, double rh) {
  // At r_h' = 0 the limit r* → 0 is finite: √(1 − r*).
  return rh > 0.0 ? shape_axial(rs) / (rs * (1.0 - rh) + rh) : std::sqrt(std::max(0.0, 1.0 - rs));
}

// Index of the coordinate axis the shaft lies along, or −1 for an oblique shaft.
int aligned_axis(const Eigen::Vector3d& e) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(std::abs(e[a]) - 1.0) < 1e-12) return a;
  }
  return -1;
}

}  // namespace

HoughOrdway::HoughOrdway(const PropellerGeometry& g, double thickness, double thrust, double torque)
    : radius_(g.radius()), hub_ratio_(g.hub_ratio), thickness_(thickness) {
  validate(g);
  if (!(thickness > 0.0)) throw PropellerError("Hough-Ordway: the disk thickness must be positive");
  const double rh = hub_ratio_, rp = radius_;
  const double denom = 8.0 * std::numbers::pi * thickness * (3.0 * rh + 4.0) * (1.0 - rh);
  ax_ = 105.0 * thrust / (denom * rp * rp);
  at_ = 105.0 * torque / (denom * rp * rp * rp);
}

double HoughOrdway::rstar(double r) const {
  return (r / radius_ - hub_ratio_) / (1.0 - hub_ratio_);
}

double HoughOrdway::axial(double r) const {
  const double rs = rstar(r);
  return rs < 0.0 || rs > 1.0 ? 0.0 : ax_ * shape_axial(rs);
}

double HoughOrdway::tangential(double r) const {
  const double rs = rstar(r);
  return rs < 0.0 || rs > 1.0 ? 0.0 : at_ * shape_tangential(rs, hub_ratio_);
}

DiskCells find_disk_cells(const PropellerGeometry& g, double thickness, const CellSet& cells,
                          int samples) {
  validate(g);
  if (!(thickness > 0.0)) throw PropellerError("disk cells: the disk thickness must be positive");
  if (samples < 1) throw PropellerError("disk cells: at least one sample per axis is needed");
  if (cells.volumes.size() != cells.centres.size() ||
      (!cells.half_extents.empty() && cells.half_extents.size() != cells.centres.size())) {
    throw PropellerError("disk cells: centres, volumes and half extents differ in length");
  }
  const DiskFrame f = frame(g);
  const double rp = g.radius(), rh = g.hub_radius(), half = 0.5 * thickness;
  DiskCells out;
  out.thickness = thickness;
  for (std::size_t c = 0; c < cells.centres.size(); ++c) {
    const Eigen::Vector3d& x = cells.centres[c];
    const Eigen::Vector3d h = cells.half_extents.empty()
                                  ? Eigen::Vector3d::Constant(0.5 * std::cbrt(cells.volumes[c]))
                                  : cells.half_extents[c];
    const double reach = h.norm();
    const Eigen::Vector3d d = x - f.centre;
    const double a = d.dot(f.axis);
    const double r = (d - a * f.axis).norm();
    if (std::abs(a) > half + reach || r > rp + reach || r + reach < rh) continue;
    // Along an axis-aligned shaft the slab overlap of the box is exact and only the cross-plane
    // is sampled (finer); an oblique shaft samples the box in 3-D.
    const int ax = aligned_axis(f.axis);
    double axial_fraction = 1.0;
    int na = samples, nb = samples, nc = samples;
    if (ax >= 0) {
      const double lo = std::max(a - h[ax], -half), hi = std::min(a + h[ax], half);
      axial_fraction = std::max(0.0, hi - lo) / (2.0 * h[ax]);
      if (axial_fraction <= 0.0) continue;
      na = 1;
      nb = nc = 2 * samples;
    }
    double inside = 0.0;
    int count = 0;
    double rsum = 0.0, ssum = 0.0;
    Eigen::Vector3d usum(0, 0, 0), tsum(0, 0, 0);
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nb; ++j) {
        for (int k = 0; k < nc; ++k) {
          Eigen::Vector3d off((2.0 * i + 1.0) / na - 1.0, (2.0 * j + 1.0) / nb - 1.0,
                              (2.0 * k + 1.0) / nc - 1.0);
          if (ax >= 0) {
            // Put the single axial sample on the shaft axis coordinate of the slab middle and
            // spread the others over the two transverse axes.
            const int t1 = (ax + 1) % 3, t2 = (ax + 2) % 3;
            Eigen::Vector3d o(0, 0, 0);
            o[t1] = (2.0 * j + 1.0) / nb - 1.0;
            o[t2] = (2.0 * k + 1.0) / nc - 1.0;
            off = o;
          }
          Eigen::Vector3d p = d + h.cwiseProduct(off);
          if (ax >= 0) p[ax] = 0.0;  // the radius does not depend on the axial position
          const double pa = p.dot(f.axis);
          if (std::abs(pa) > half) continue;
          const Eigen::Vector3d rho = p - pa * f.axis;
          const double pr = rho.norm();
          if (pr < rh || pr > rp || pr == 0.0) continue;
          ++count;
          rsum += pr;
          usum += rho / pr;
          const double rs = (pr / rp - g.hub_ratio) / (1.0 - g.hub_ratio);
          ssum += shape_axial(rs);
          tsum += shape_tangential(rs, g.hub_ratio) * f.spin.cross(rho / pr);
        }
      }
    }
    const double per_sample = axial_fraction / (na * nb * nc);
    inside = count * per_sample;
    if (count == 0) continue;
    out.cell.push_back(c);
    out.disk_volume.push_back(inside * cells.volumes[c]);
    out.radius.push_back(rsum / count);
    out.theta.push_back(std::atan2(usum.dot(f.side), usum.dot(f.up)));
    out.axial_shape.push_back(ssum * per_sample);
    out.tangential_shape.push_back(tsum * per_sample);
    out.total_volume += out.disk_volume.back();
  }
  return out;
}

BodyForce hough_ordway_body_force(const PropellerGeometry& g, const DiskCells& disk,
                                  std::size_t cell_count, std::span<const Eigen::Vector3d> centres,
                                  std::span<const double> volumes, double thrust, double torque) {
  if (disk.cell.empty()) {
    throw PropellerError(
        fmt::format("propeller disk (centre {:.4g}, {:.4g}, {:.4g} m, D {:.4g} m) covers no grid "
                    "cell: check the "
                    "propeller position against the grid",
                    g.centre.x(), g.centre.y(), g.centre.z(), g.diameter));
  }
  const DiskFrame f = frame(g);
  BodyForce out;
  out.density.assign(cell_count, Eigen::Vector3d::Zero());
  // Unit amplitudes first, then the scales that make the discrete sums exact.
  double t_sum = 0.0, q_sum = 0.0;
  for (std::size_t m = 0; m < disk.cell.size(); ++m) {
    const std::size_t c = disk.cell[m];
    t_sum += disk.axial_shape[m] * volumes[c];
    q_sum += (centres[c] - f.centre).cross(disk.tangential_shape[m]).dot(f.spin) * volumes[c];
  }
  const double ax = t_sum > 0.0 ? thrust / t_sum : 0.0;
  const double at = q_sum != 0.0 ? torque / q_sum : 0.0;
  for (std::size_t m = 0; m < disk.cell.size(); ++m) {
    const std::size_t c = disk.cell[m];
    out.density[c] = ax * disk.axial_shape[m] * f.axis + at * disk.tangential_shape[m];
  }
  // The analytic amplitude for the disk as sampled: A = 105 T/(8π Δ R² (3r_h'+4)(1−r_h')) with
  // the nominal Δ; the ratio to the one used says how well the cells resolve the shape.
  const double rp = g.radius(), rh = g.hub_ratio;
  const double delta = disk.thickness;
  const double denom = 8.0 * std::numbers::pi * delta * (3.0 * rh + 4.0) * (1.0 - rh);
  const double ax_exact = 105.0 * thrust / (denom * rp * rp);
  const double at_exact = 105.0 * torque / (denom * rp * rp * rp);
  out.axial_scale = thrust != 0.0 ? ax / ax_exact : 1.0;
  out.tangential_scale = torque != 0.0 ? at / at_exact : 1.0;
  return out;
}

void attach_inflow_sampling(DiskCells& disk, const PropellerGeometry& g,
                            std::span<const Eigen::Vector3d> centres,
                            std::span<const double> volumes, double offset) {
  disk.upstream.clear();
  disk.downstream.clear();
  if (!(offset > 0.0) || disk.cell.empty()) return;
  const DiskFrame f = frame(g);
  // Candidates: cells in the box around the disk that the two sampling planes can reach.
  double hmax = 0.0;
  for (std::size_t c : disk.cell) hmax = std::max(hmax, std::cbrt(volumes[c]));
  const double reach_axial = offset + 2.0 * hmax, reach_radial = g.radius() + 2.0 * hmax;
  std::vector<std::size_t> cand;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const Eigen::Vector3d d = centres[c] - f.centre;
    const double a = d.dot(f.axis);
    if (std::abs(a) <= reach_axial && (d - a * f.axis).norm() <= reach_radial) cand.push_back(c);
  }
  auto nearest = [&](const Eigen::Vector3d& p, std::size_t fallback, double limit) {
    std::size_t best = fallback;
    double bd = limit * limit;
    for (std::size_t c : cand) {
      const double d2 = (centres[c] - p).squaredNorm();
      if (d2 < bd) {
        bd = d2;
        best = c;
      }
    }
    return best;
  };
  for (std::size_t m = 0; m < disk.cell.size(); ++m) {
    const std::size_t c = disk.cell[m];
    const double limit = 2.0 * std::cbrt(volumes[c]) + 1e-12;
    disk.upstream.push_back(nearest(centres[c] - offset * f.axis, c, limit));
    disk.downstream.push_back(nearest(centres[c] + offset * f.axis, c, limit));
  }
}

ForceMoment integrate(std::span<const Eigen::Vector3d> density,
                      std::span<const Eigen::Vector3d> centres, std::span<const double> volumes,
                      const Eigen::Vector3d& about) {
  ForceMoment fm;
  for (std::size_t c = 0; c < density.size(); ++c) {
    const Eigen::Vector3d f = density[c] * volumes[c];
    fm.force += f;
    fm.moment += (centres[c] - about).cross(f);
  }
  return fm;
}

}  // namespace hullopt::selfprop
