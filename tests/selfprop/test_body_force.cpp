// Hough–Ordway body force: the shapes integrate to T and Q (quadrature), and the mapping onto a
// Cartesian grid gives T and Q, the sense of rotation, and nothing in the hub.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hullopt/selfprop/body_force.hpp"

using namespace hullopt::selfprop;

namespace {

PropellerGeometry screw() {
  PropellerGeometry g;
  g.diameter = 0.2;
  g.hub_ratio = 0.2;
  g.centre = Eigen::Vector3d(1.0, 0.05, -0.1);
  return g;
}

// Composite Simpson on [a, b].
template <class F>
double simpson(F f, double a, double b, int n = 40000) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

struct Box {
  std::vector<Eigen::Vector3d> centres, half;
  std::vector<double> volumes;
};

Box cartesian(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int nx, int ny, int nz) {
  Box b;
  const Eigen::Vector3d h = (hi - lo).cwiseQuotient(Eigen::Vector3d(nx, ny, nz));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        b.centres.push_back(lo + h.cwiseProduct(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)));
        b.half.push_back(0.5 * h);
        b.volumes.push_back(h.prod());
      }
    }
  }
  return b;
}

}  // namespace

TEST(HoughOrdway, QuadratureReturnsThrustAndTorque) {
  const PropellerGeometry g = screw();
  const double dx = 0.02, t = 100.0, q = 3.0;
  const HoughOrdway ho(g, dx, t, q);
  const double rh = g.hub_radius(), rp = g.radius();
  const double thrust =
      simpson([&](double r) { return ho.axial(r) * 2 * std::numbers::pi * r * dx; }, rh, rp);
  const double torque = simpson(
      [&](double r) { return ho.tangential(r) * r * 2 * std::numbers::pi * r * dx; }, rh, rp);
  EXPECT_NEAR(thrust / t, 1.0, 1e-6);
  EXPECT_NEAR(torque / q, 1.0, 1e-6);
  // Zero in the hub and beyond the tip, peak inside.
  EXPECT_EQ(ho.axial(0.5 * rh), 0.0);
  EXPECT_EQ(ho.axial(1.01 * rp), 0.0);
  EXPECT_GT(ho.axial(0.7 * rp), 0.0);
}

TEST(HoughOrdway, QuadratureHoldsForOtherHubRatios) {
  // The (3 r_h' + 4) of A_θ (physics.md §4; one public code writes 3 + 4 r_h').
  for (double hub : {0.0, 0.1, 0.3, 0.5}) {
    PropellerGeometry g = screw();
    g.hub_ratio = hub;
    const HoughOrdway ho(g, 0.01, 1.0, 1.0);
    const double torque =
        simpson([&](double r) { return ho.tangential(r) * r * 2 * std::numbers::pi * r * 0.01; },
                g.hub_radius(), g.radius());
    EXPECT_NEAR(torque, 1.0, 1e-5) << "hub ratio " << hub;
  }
}

TEST(BodyForce, CartesianGridIntegratesToThrustAndTorque) {
  const PropellerGeometry g = screw();
  const double t = 50.0, q = 1.5, dx = 0.1 * g.diameter;
  // Cells of D/30 across the disk, D/20 along the shaft: the disk is resolved.
  const Eigen::Vector3d c = g.centre;
  const Box box = cartesian(c - Eigen::Vector3d(0.03, 0.12, 0.12),
                            c + Eigen::Vector3d(0.03, 0.12, 0.12), 6, 36, 36);
  const DiskCells disk = find_disk_cells(g, dx, CellSet{box.centres, box.volumes, box.half});
  ASSERT_FALSE(disk.cell.empty());
  const double annulus =
      std::numbers::pi * (g.radius() * g.radius() - g.hub_radius() * g.hub_radius()) * dx;
  EXPECT_NEAR(disk.total_volume / annulus, 1.0, 5e-3);
  const BodyForce bf =
      hough_ordway_body_force(g, disk, box.centres.size(), box.centres, box.volumes, t, q);
  // The shapes as sampled on the cells already integrate to T and Q within 0.5 %...
  EXPECT_NEAR(bf.axial_scale, 1.0, 5e-3);
  EXPECT_NEAR(bf.tangential_scale, 1.0, 5e-3);
  // ...and the mapped force integrates to them exactly.
  const ForceMoment fm = integrate(bf.density, box.centres, box.volumes, g.centre);
  EXPECT_NEAR(fm.force.x(), t, 1e-9 * t);
  EXPECT_NEAR(fm.moment.dot(g.spin_axis()), q, 1e-9 * q);
  // No side force, no moment about other axes (symmetric loading).
  EXPECT_LT(std::abs(fm.force.y()) + std::abs(fm.force.z()), 1e-3 * t);
  EXPECT_LT(std::abs(fm.moment.y()) + std::abs(fm.moment.z()), 1e-3 * q);
}

TEST(BodyForce, CubeCellsWithoutExtentsAlsoResolve) {
  const PropellerGeometry g = screw();
  const double h = g.diameter / 25;
  const Box box = cartesian(g.centre - Eigen::Vector3d(2 * h, 0.12, 0.12),
                            g.centre + Eigen::Vector3d(2 * h, 0.12, 0.12), 4, 30, 30);
  const DiskCells disk =
      find_disk_cells(g, 0.1 * g.diameter, CellSet{box.centres, box.volumes, {}}, 5);
  const BodyForce bf =
      hough_ordway_body_force(g, disk, box.centres.size(), box.centres, box.volumes, 1.0, 1.0);
  EXPECT_NEAR(bf.axial_scale, 1.0, 5e-3);
  EXPECT_NEAR(bf.tangential_scale, 1.0, 5e-3);
}

TEST(BodyForce, RotationSenseAndHub) {
  PropellerGeometry g = screw();
  const Box box = cartesian(g.centre - Eigen::Vector3d(0.02, 0.11, 0.11),
                            g.centre + Eigen::Vector3d(0.02, 0.11, 0.11), 2, 22, 22);
  const DiskCells disk = find_disk_cells(g, 0.02, CellSet{box.centres, box.volumes, box.half});
  const BodyForce bf =
      hough_ordway_body_force(g, disk, box.centres.size(), box.centres, box.volumes, 10.0, 1.0);
  double top_fy = 0.0, in_hub = 0.0;
  for (std::size_t i = 0; i < box.centres.size(); ++i) {
    const Eigen::Vector3d d = box.centres[i] - g.centre;
    const double r = std::hypot(d.y(), d.z());
    if (d.z() > 0.5 * g.radius() && std::abs(d.y()) < 0.2 * g.radius()) top_fy += bf.density[i].y();
    if (r + box.half[i].tail<2>().norm() < g.hub_radius()) in_hub += bf.density[i].norm();
    EXPECT_GE(bf.density[i].x(), 0.0);  // the water is pushed aft everywhere
  }
  EXPECT_GT(top_fy, 0.0);  // clockwise from astern: water at the top dragged to starboard
  EXPECT_EQ(in_hub, 0.0);
  g.rotation = Rotation::CounterClockwise;
  const BodyForce ccw = hough_ordway_body_force(
      g, find_disk_cells(g, 0.02, CellSet{box.centres, box.volumes, box.half}), box.centres.size(),
      box.centres, box.volumes, 10.0, 1.0);
  const ForceMoment fm = integrate(ccw.density, box.centres, box.volumes, g.centre);
  EXPECT_NEAR(fm.moment.x(), 1.0, 1e-9);  // spin along +x now
}

TEST(BodyForce, DiskOffTheGridIsAClearError) {
  PropellerGeometry g = screw();
  const Box box = cartesian(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1), 2, 2, 2);
  const DiskCells disk = find_disk_cells(g, 0.02, CellSet{box.centres, box.volumes, box.half});
  EXPECT_TRUE(disk.cell.empty());
  try {
    (void)hough_ordway_body_force(g, disk, box.centres.size(), box.centres, box.volumes, 1, 1);
    FAIL();
  } catch (const PropellerError& e) {
    EXPECT_NE(std::string(e.what()).find("covers no grid cell"), std::string::npos);
  }
}
