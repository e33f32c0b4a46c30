#include "hullopt/selfprop/open_water.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "hullopt/selfprop/bseries_table.hpp"
#include "hullopt/selfprop/roots.hpp"

namespace hullopt::selfprop {

namespace {

constexpr double kJScanEnd = 3.0;

double horner(const std::vector<double>& c, double x) {
  double v = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) v = v * x + *it;
  return v;
}

template <std::size_t N>
double polynomial(const std::array<bseries::Term, N>& terms, double j, double pd, double ae, int z,
                  double l) {
  double sum = 0.0;
  for (const bseries::Term& t : terms) {
    sum += t.c * std::pow(j, t.s) * std::pow(pd, t.t) * std::pow(ae, t.u) * std::pow(z, t.v) *
           std::pow(l, t.w);
  }
  return sum;
}

}  // namespace

double OpenWaterModel::j_zero_thrust() const {
  // First sign change of K_T on a scan, then Brent.
  const int steps = 300;
  double a = 0.0, fa = kt(0.0);
  if (!(fa > 0.0)) throw PropellerError(describe() + ": K_T(0) is not positive");
  for (int i = 1; i <= steps; ++i) {
    const double b = kJScanEnd * i / steps, fb = kt(b);
    if (fb <= 0.0) return brent_root([this](double j) { return kt(j); }, a, b);
    a = b;
    fa = fb;
  }
  throw PropellerError(describe() + ": K_T does not reach zero for J < 3");
}

double open_water_efficiency(const OpenWaterModel& model, double j) {
  return j * model.kt(j) / (2.0 * std::numbers::pi * model.kq(j));
}

double j_from_kt(const OpenWaterModel& model, double kt) {
  const double k0 = model.kt(0.0);
  if (!(kt > 0.0) || kt > k0) {
    throw PropellerError(fmt::format("{}: K_T = {:.5g} is outside the first quadrant (0, {:.5g}]",
                                     model.describe(), kt, k0));
  }
  const double j0 = model.j_zero_thrust();
  return brent_root([&](double j) { return model.kt(j) - kt; }, 0.0, j0);
}

double j_from_kt_over_j2(const OpenWaterModel& model, double c) {
  if (!(c > 0.0) || !std::isfinite(c)) {
    throw PropellerError(fmt::format("{}: K_T/J^2 = {:.5g} must be positive", model.describe(), c));
  }
  const double j0 = model.j_zero_thrust();
  // K_T/J² → ∞ as J → 0; start the bracket where it is surely above c.
  double a = j0;
  do {
    a *= 0.5;
  } while (model.kt(a) / (a * a) < c && a > 1e-8);
  if (model.kt(a) / (a * a) < c) {
    throw PropellerError(fmt::format("{}: no J gives K_T/J^2 = {:.5g}", model.describe(), c));
  }
  return brent_root([&](double j) { return model.kt(j) / (j * j) - c; }, a, j0);
}

TabulatedOpenWater::TabulatedOpenWater(std::vector<Point> points, int degree, std::string source)
    : points_(std::move(points)), degree_(degree), source_(std::move(source)) {
  std::vector<double> js;
  for (const Point& p : points_) {
    if (!std::isfinite(p.j) || !std::isfinite(p.kt) || !std::isfinite(p.kq) || p.j < 0.0) {
      throw PropellerError(source_ + ": open-water points must be finite with J >= 0");
    }
    js.push_back(p.j);
  }
  std::sort(js.begin(), js.end());
  const auto distinct = std::unique(js.begin(), js.end()) - js.begin();
  if (degree < 1 || distinct <= degree) {
    throw PropellerError(
        fmt::format("{}: a degree-{} fit needs more than {} distinct J values, the table has {}",
                    source_, degree, degree, distinct));
  }
  const auto m = static_cast<Eigen::Index>(points_.size());
  Eigen::MatrixXd a(m, degree + 1);
  Eigen::VectorXd bt(m), bq(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Point& p = points_[static_cast<std::size_t>(i)];
    for (int d = 0; d <= degree; ++d) a(i, d) = std::pow(p.j, d);
    bt(i) = p.kt;
    bq(i) = p.kq;
  }
  const auto qr = a.colPivHouseholderQr();
  const Eigen::VectorXd ct = qr.solve(bt), cq = qr.solve(bq);
  kt_coef_.assign(ct.data(), ct.data() + ct.size());
  kq_coef_.assign(cq.data(), cq.data() + cq.size());
  double st = 0.0, sq = 0.0;
  for (const Point& p : points_) {
    const double rt = kt(p.j) - p.kt, rq = kq(p.j) - p.kq;
    st += rt * rt;
    sq += rq * rq;
    kt_max_ = std::max(kt_max_, std::abs(rt));
    kq_max_ = std::max(kq_max_, std::abs(rq));
  }
  kt_rms_ = std::sqrt(st / static_cast<double>(m));
  kq_rms_ = std::sqrt(sq / static_cast<double>(m));
}

double TabulatedOpenWater::kt(double j) const {
  return horner(kt_coef_, j);
}
double TabulatedOpenWater::kq(double j) const {
  return horner(kq_coef_, j);
}

std::string TabulatedOpenWater::describe() const {
  return fmt::format("table {} (degree-{} least-squares fit)", source_, degree_);
}

TabulatedOpenWater read_open_water_csv(const std::filesystem::path& file, int degree) {
  std::ifstream in(file);
  if (!in) {
    throw PropellerError(file.string() + ": cannot open the open-water table (check the path)");
  }
  std::string line;
  int line_no = 0;
  int cj = -1, ct = -1, cq = -1;
  double q_scale = 1.0;
  std::vector<TabulatedOpenWater::Point> points;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto cells = split(line);
    if (cj < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        std::string h = cells[i];
        std::transform(h.begin(), h.end(), h.begin(),
                       [](unsigned char ch) { return std::toupper(ch); });
        if (h == "J") cj = static_cast<int>(i);
        if (h == "KT") ct = static_cast<int>(i);
        if (h == "KQ") cq = static_cast<int>(i);
        if (h == "10KQ") {
          cq = static_cast<int>(i);
          q_scale = 0.1;
        }
      }
      if (cj < 0 || ct < 0 || cq < 0) {
        throw PropellerError(
            fmt::format("{}:{}: the header must name the columns J, KT and KQ or 10KQ",
                        file.string(), line_no));
      }
      continue;
    }
    const auto need = static_cast<std::size_t>(std::max({cj, ct, cq}));
    if (cells.size() <= need) {
      throw PropellerError(fmt::format("{}:{}: too few columns", file.string(), line_no));
    }
    try {
      std::size_t used = 0;
      auto num = [&](int c) {
        const std::string& s = cells[static_cast<std::size_t>(c)];
        const double v = std::stod(s, &used);
        if (used != s.size()) throw std::invalid_argument(s);
        return v;
      };
      points.push_back({num(cj), num(ct), q_scale * num(cq)});
    } catch (const std::exception&) {
      throw PropellerError(
          fmt::format("{}:{}: not a number in '{}'", file.string(), line_no, line));
    }
  }
  if (cj < 0) throw PropellerError(file.string() + ": no header line (J, KT, KQ or 10KQ)");
  return TabulatedOpenWater(std::move(points), degree, file.filename().string());
}

BSeriesOpenWater::BSeriesOpenWater(int blades, double ae_a0, double p_d, double reynolds)
    : z_(blades), ae_(ae_a0), pd_(p_d), rn_(reynolds) {
  if (blades < 2 || blades > 7) {
    throw PropellerError(
        fmt::format("B-series: Z = {} is outside the series (2 to 7 blades)", blades));
  }
  if (!(ae_a0 >= 0.30 && ae_a0 <= 1.05)) {
    throw PropellerError(
        fmt::format("B-series: Ae/Ao = {} is outside the series (0.30 to 1.05)", ae_a0));
  }
  if (!(p_d >= 0.5 && p_d <= 1.4)) {
    throw PropellerError(
        fmt::format("B-series: P/D = {} is outside the regression (0.5 to 1.4)", p_d));
  }
  if (!(reynolds > 0.0) || !std::isfinite(reynolds)) {
    throw PropellerError("B-series: the blade Reynolds number must be positive");
  }
}

double BSeriesOpenWater::kt(double j) const {
  double v = polynomial(bseries::kKt, j, pd_, ae_, z_, 0.0);
  if (rn_ > 2e6) v += polynomial(bseries::kDeltaKt, j, pd_, ae_, z_, std::log10(rn_) - 0.301);
  return v;
}

double BSeriesOpenWater::kq(double j) const {
  double v = polynomial(bseries::kKq, j, pd_, ae_, z_, 0.0);
  if (rn_ > 2e6) v += polynomial(bseries::kDeltaKq, j, pd_, ae_, z_, std::log10(rn_) - 0.301);
  return v;
}

std::string BSeriesOpenWater::describe() const {
  return fmt::format("Wageningen B{}-{:.0f} P/D {:.4g}{}", z_, 100.0 * ae_, pd_,
                     rn_ > 2e6 ? fmt::format(" at Rn {:.3g}", rn_) : std::string());
}

double bseries_blade_reynolds(int blades, double ae_a0, double diameter, double va, double n,
                              double nu) {
  const double chord = 2.073 * ae_a0 * diameter / blades;
  const double w = std::hypot(va, 0.75 * std::numbers::pi * n * diameter);
  return chord * w / nu;
}

}  // namespace hullopt::selfprop
