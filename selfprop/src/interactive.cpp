#include "hullopt/selfprop/interactive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hullopt::selfprop {

namespace {
constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
constexpr double two_pi = 2.0 * std::numbers::pi;

double wrap(double theta) {
  double t = std::fmod(theta, two_pi);
  return t < 0.0 ? t + two_pi : t;
}
}  // namespace

InteractiveDisk::InteractiveDisk(BladeElementModel model, PanelDisk panels, const DiskCells& disk,
                                 std::span<const Eigen::Vector3d> centres, Induction induction,
                                 VortexWakeSettings wake)
    : model_(std::move(model)), panels_(panels), disk_(disk) {
  if (panels_.n_theta < 1 || panels_.n_r < 1) {
    throw PropellerError("interactive propeller: the panel disk needs at least 1 x 1 panels");
  }
  if (induction == Induction::Vortex) vortex_.emplace(model_.geometry(), panels_, wake);
  if (disk_.cell.empty()) throw PropellerError("interactive propeller: the disk covers no cell");
  const PropellerGeometry& g = model_.geometry();
  axis_ = g.shaft_direction.normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - axis_.z() * axis_;
  if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitY() - axis_.y() * axis_;
  up.normalize();
  const Eigen::Vector3d side = up.cross(axis_), spin = g.spin_axis();
  const std::size_t nd = disk_.cell.size();
  radial_.resize(nd);
  blade_dir_.resize(nd);
  lever_.resize(nd);
  panel_of_.resize(nd);
  const double rh = g.hub_radius(), rp = g.radius();
  const double dth = two_pi / panels_.n_theta;
  for (std::size_t m = 0; m < nd; ++m) {
    const double th = disk_.theta[m];
    radial_[m] = std::cos(th) * up + std::sin(th) * side;
    blade_dir_[m] = spin.cross(radial_[m]);
    lever_[m] = (centres[disk_.cell[m]] - g.centre).cross(blade_dir_[m]).dot(spin);
    const int ir =
        std::clamp(static_cast<int>(std::floor((disk_.radius[m] - rh) / (rp - rh) * panels_.n_r)),
                   0, panels_.n_r - 1);
    const int it = std::clamp(static_cast<int>(std::floor(wrap(th) / dth)), 0, panels_.n_theta - 1);
    panel_of_[m] = static_cast<std::size_t>(it + panels_.n_theta * ir);
  }
  // Panels no cell centre falls in read the nearest disk cell.
  std::vector<int> count(panels_.size(), 0);
  for (std::size_t p : panel_of_) ++count[p];
  fallback_.assign(panels_.size(), npos);
  for (int ir = 0; ir < panels_.n_r; ++ir) {
    for (int it = 0; it < panels_.n_theta; ++it) {
      const std::size_t p = static_cast<std::size_t>(it + panels_.n_theta * ir);
      if (count[p] > 0) continue;
      const double r = panels_.radius(g, ir), th = panels_.theta(it);
      const Eigen::Vector3d at = g.centre + r * (std::cos(th) * up + std::sin(th) * side);
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t m = 0; m < nd; ++m) {
        const double d2 = (centres[disk_.cell[m]] - at).squaredNorm();
        if (d2 < best) {
          best = d2;
          fallback_[p] = m;
        }
      }
    }
  }
  u_total_.assign(nd, 0.0);
  u_induced_.assign(nd, 0.0);
  u_effective_.assign(nd, 0.0);
  v_effective_.assign(nd, 0.0);
  t_induced_.assign(nd, 0.0);
  panel_inflow_.assign(panels_.size(), SectionInflow{});
}

void InteractiveDisk::read_inflow(std::span<const Eigen::Vector3d> velocities, double speed) {
  const std::size_t nd = disk_.cell.size();
  std::vector<double> wsum(panels_.size(), 0.0);
  std::vector<SectionInflow> sum(panels_.size());
  for (std::size_t m = 0; m < nd; ++m) {
    const Eigen::Vector3d& v = velocities[disk_.cell[m]];
    u_total_[m] = v.dot(axis_);
    u_effective_[m] = u_total_[m] - u_induced_[m];
    v_effective_[m] = v.dot(blade_dir_[m]) - t_induced_[m];
    const std::size_t p = panel_of_[m];
    const double w = disk_.disk_volume[m];
    wsum[p] += w;
    sum[p].axial += w * u_effective_[m];
    sum[p].tangential += w * v_effective_[m];
  }
  for (std::size_t p = 0; p < panels_.size(); ++p) {
    if (wsum[p] > 0.0) {
      panel_inflow_[p] = {speed * sum[p].axial / wsum[p], speed * sum[p].tangential / wsum[p]};
    } else {
      const std::size_t m = fallback_[p];
      panel_inflow_[p] = {speed * u_effective_[m], speed * v_effective_[m]};
    }
  }
}

DiskSolution InteractiveDisk::solve(double n, double rho) const {
  if (vortex_) return solve_disk_vortex(model_, *vortex_, panel_inflow_, n, rho);
  return solve_disk(model_, panels_, panel_inflow_, n, rho);
}

InteractiveDisk::Stencil InteractiveDisk::stencil(std::size_t m) const {
  const PropellerGeometry& g = model_.geometry();
  const double rh = g.hub_radius(), rp = g.radius();
  double s = (disk_.radius[m] - rh) / (rp - rh) * panels_.n_r - 0.5;
  int r0 = static_cast<int>(std::floor(s));
  double tr = s - r0;
  if (r0 < 0) {
    r0 = 0;
    tr = 0.0;
  }
  if (r0 >= panels_.n_r - 1) {
    r0 = panels_.n_r - 1;
    tr = 0.0;
  }
  const int r1 = std::min(r0 + 1, panels_.n_r - 1);
  const double u = wrap(disk_.theta[m]) / (two_pi / panels_.n_theta) - 0.5;
  const int t0f = static_cast<int>(std::floor(u));
  const double tt = u - t0f;
  const int t0 = (t0f % panels_.n_theta + panels_.n_theta) % panels_.n_theta;
  const int t1 = (t0 + 1) % panels_.n_theta;
  auto idx = [&](int it, int ir) { return static_cast<std::size_t>(it + panels_.n_theta * ir); };
  return Stencil{{idx(t0, r0), idx(t1, r0), idx(t0, r1), idx(t1, r1)},
                 {(1 - tt) * (1 - tr), tt * (1 - tr), (1 - tt) * tr, tt * tr}};
}

double InteractiveDisk::mean_effective() const {
  double s = 0.0;
  for (std::size_t m = 0; m < disk_.cell.size(); ++m) s += disk_.disk_volume[m] * u_effective_[m];
  return s / disk_.total_volume;
}

BodyForce InteractiveDisk::apply(const DiskSolution& sol, std::size_t cell_count,
                                 std::span<const double> volumes, double speed, double relaxation) {
  const std::size_t nd = disk_.cell.size();
  BodyForce out;
  out.density.assign(cell_count, Eigen::Vector3d::Zero());
  std::vector<double> fa(nd), ft(nd), u_induced_new(nd), t_induced_new(nd);
  double t_sum = 0.0, q_sum = 0.0;
  const double delta = disk_.thickness;
  for (std::size_t m = 0; m < nd; ++m) {
    const Stencil st = stencil(m);
    double pt = 0.0, pq = 0.0, ua = 0.0, ut = 0.0;
    for (int k = 0; k < 4; ++k) {
      const SectionLoad& l = sol.load[st.p[k]];
      pt += st.w[k] * l.thrust_per_area;
      pq += st.w[k] * l.torque_per_area;
      ua += st.w[k] * l.induced_axial;
      ut += st.w[k] * l.induced_tangential;
    }
    const std::size_t c = disk_.cell[m];
    const double frac = disk_.disk_volume[m] / volumes[c];
    fa[m] = pt / delta * frac;
    ft[m] = disk_.radius[m] > 0.0 ? pq / (disk_.radius[m] * delta) * frac : 0.0;
    t_sum += fa[m] * volumes[c];
    q_sum += ft[m] * lever_[m] * volumes[c];
    u_induced_new[m] = ua / speed;
    t_induced_new[m] = ut / speed;
  }
  const double ax = t_sum != 0.0 ? sol.thrust / t_sum : 1.0;
  const double at = q_sum != 0.0 ? sol.torque / q_sum : 1.0;
  const double w = applied_.empty() ? 1.0 : relaxation;
  applied_.resize(nd, Eigen::Vector3d::Zero());
  for (std::size_t m = 0; m < nd; ++m) {
    const Eigen::Vector3d f = ax * fa[m] * axis_ + at * ft[m] * blade_dir_[m];
    if (w == 1.0) {  // exactly the new load
      applied_[m] = f;
      u_induced_[m] = u_induced_new[m];
      t_induced_[m] = t_induced_new[m];
    } else {
      applied_[m] += w * (f - applied_[m]);
      u_induced_[m] += w * (u_induced_new[m] - u_induced_[m]);
      t_induced_[m] += w * (t_induced_new[m] - t_induced_[m]);
    }
    out.density[disk_.cell[m]] = applied_[m];
  }
  out.axial_scale = ax;
  out.tangential_scale = at;
  return out;
}

}  // namespace hullopt::selfprop
